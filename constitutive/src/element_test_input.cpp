// Element-test input files: declared tables and reading (element_test_io.hpp,
// docs/element-test.md). Every value goes through a ParamTable, so unknown keys, wrong types and
// out-of-range values are reported with file:line; relations are checked with require().
#include "clastic/constitutive/element_test_io.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>

namespace clastic::constitutive {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

ParamSpec increments_spec() {
  return integer("increments", 100, 1, 10000000,
                 "nominal increments over the stage (the driver halves an increment that fails)");
}
// A stage kind's table: `steps` (the glossary's time steps of a DEM stage) was the key of the
// increments.
ParamTable stage_table(std::string section, std::string doc, std::vector<ParamSpec> specs) {
  return ParamTable(std::move(section), std::move(doc), std::move(specs))
      .renamed("steps", "increments");
}
ParamSpec value_spec() {
  return real("value", "Pa or -", std::nullopt, -inf, inf,
              "target of `until`: absolute for p, q, sigma_a [Pa] and eta [-]; the change over "
              "the stage for eps_a, eps_v, eps_q [-]");
}
ParamSpec until_spec(std::vector<std::string> allowed, const char* doc) {
  const std::string def = allowed.front();
  return choice("until", std::move(allowed), def, doc);
}

const std::map<std::string, Target>& target_names() {
  static const std::map<std::string, Target> m = {
      {"p", Target::P},        {"q", Target::Q},
      {"eta", Target::Eta},    {"sigma_a", Target::SigmaA},
      {"eps_a", Target::EpsA}, {"eps_v", Target::EpsV},
      {"eps_q", Target::EpsQ}};
  return m;
}

// The table of each stage kind, built once.
struct StageTables {
  ParamTable isotropic = stage_table(
      "stages.isotropic",
      "`type: isotropic`: equal changes of the three normal stresses (loading or unloading).",
      {until_spec({"p", "eps_v"}, "what the stage drives to"), value_spec(), increments_spec()});
  ParamTable oedometric = stage_table(
      "stages.oedometric",
      "`type: oedometric`: one-dimensional (K0) compression or unloading, no lateral strain.",
      {until_spec({"eps_a", "p", "q", "sigma_a"}, "what the stage drives to"), value_spec(),
       increments_spec()});
  ParamTable drained_triaxial = stage_table(
      "stages.drained_triaxial",
      "`type: drained_triaxial`: constant cell pressure (lateral stresses held); compression "
      "for a positive eps_a / q change, extension for a negative one.",
      {until_spec({"eps_a", "eps_q", "eps_v", "p", "q", "eta", "sigma_a"},
                  "what the stage drives to"),
       value_spec(), increments_spec()});
  ParamTable undrained_triaxial = stage_table(
      "stages.undrained_triaxial",
      "`type: undrained_triaxial`: no volume change at constant cell pressure; records the "
      "excess pore pressure u.",
      {until_spec({"eps_a", "eps_q", "p", "q", "eta", "sigma_a"}, "what the stage drives to"),
       value_spec(), increments_spec()});
  ParamTable constant_p = stage_table(
      "stages.constant_p",
      "`type: constant_p`: shear at constant mean effective stress, lateral stresses equal.",
      {until_spec({"eps_q", "eps_a", "q", "eta"}, "what the stage drives to"), value_spec(),
       increments_spec()});
  ParamTable stress_path = stage_table(
      "stages.stress_path",
      "`type: stress_path`: a straight drained path dq/dp = slope from the current state, "
      "lateral stresses equal.",
      {real("slope", "-", std::nullopt, -inf, inf, "dq/dp of the path"),
       until_spec({"q", "p", "eta", "eps_q", "eps_v", "eps_a"}, "what the stage drives to"),
       value_spec(), increments_spec()});
  ParamTable mixed = stage_table(
      "stages.mixed",
      "`type: mixed`: `control: [c1, c2, c3]` (principal axes, shear strains held) or six "
      "entries (Voigt xx yy zz yz xz xy), each `strain` or `stress`; `change: [...]` the change "
      "of each controlled component over the stage [- or Pa].",
      {increments_spec()});
  ParamTable simple_shear =
      stage_table("stages.simple_shear",
                  "`type: simple_shear`: gamma_xy driven with normal x; no strain along y and z.",
                  {real("gamma", "-", std::nullopt, -1.0, 1.0,
                        "change of the engineering shear strain "
                        "gamma_xy over the stage"),
                   choice("normal", {"constant_stress", "constant_height"}, "constant_stress",
                          "the normal (x) direction: stress held or strain held"),
                   increments_spec()});
};

const StageTables& tables() {
  static const StageTables t;
  return t;
}

const std::vector<std::string>& kinds() {
  static const std::vector<std::string> k = {
      "isotropic",   "oedometric", "drained_triaxial", "undrained_triaxial", "constant_p",
      "stress_path", "mixed",      "simple_shear"};
  return k;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v)
    s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Target and value of a principal-axis stage, with the value checked against the target.
std::pair<Target, double> read_target(const ParamValues& v) {
  const Target t = target_names().at(v.text("until"));
  const double value = v.real("value");
  switch (t) {
  case Target::P:
  case Target::SigmaA:
    v.require(value > 0, "value",
              fmt::format("{} must be a compressive (positive) stress", target_name(t)),
              "value > 0 [Pa]");
    break;
  case Target::Eta:
    v.require(std::abs(value) < 3, "value", "stress ratio out of range", "|eta| < 3");
    break;
  case Target::EpsA:
  case Target::EpsV:
  case Target::EpsQ:
    v.require(std::abs(value) <= 1, "value", "strain change beyond small strain",
              "|value| <= 1 (a change over the stage)");
    break;
  case Target::Q:
    break;
  }
  return {t, value};
}

Stage read_stage(const Section& item, std::vector<ParamValues>& values) {
  if (!item.is_map())
    throw InputError(item.where(), item.path(), item.scalar(), "a stage must be a mapping",
                     "type: <kind> with its keys");
  if (!item.has("type"))
    throw InputError(item.where(), item.key_path("type"), "", "required parameter is missing",
                     "one of: " + join(kinds()));
  const YAML::Node tn = item.node()["type"];
  const std::string type = tn.IsScalar() ? tn.Scalar() : "<not a scalar>";
  const auto& T = tables();
  const auto principal = [&](const ParamTable& table, auto make) {
    ParamValues v = item.read(table, {"type"});
    const auto [t, value] = read_target(v);
    Stage s = make(t, value, int(v.integer("increments")));
    values.push_back(std::move(v));
    return s;
  };
  if (type == "isotropic") return principal(T.isotropic, isotropic_stage);
  if (type == "oedometric") return principal(T.oedometric, oedometric_stage);
  if (type == "drained_triaxial") return principal(T.drained_triaxial, drained_triaxial_stage);
  if (type == "undrained_triaxial")
    return principal(T.undrained_triaxial, undrained_triaxial_stage);
  if (type == "constant_p") return principal(T.constant_p, constant_p_stage);
  if (type == "stress_path") {
    ParamValues v = item.read(T.stress_path, {"type"});
    const auto [t, value] = read_target(v);
    Stage s = stress_path_stage(v.real("slope"), t, value, int(v.integer("increments")));
    values.push_back(std::move(v));
    return s;
  }
  if (type == "simple_shear") {
    ParamValues v = item.read(T.simple_shear, {"type"});
    Stage s = simple_shear_stage(v.real("gamma"), v.text("normal") == "constant_stress",
                                 int(v.integer("increments")));
    values.push_back(std::move(v));
    return s;
  }
  if (type == "mixed") {
    ParamValues v = item.read(T.mixed, {"type", "control", "change"});
    const Section control = item.child("control");
    if (!control.is_sequence())
      item.fail("control", control.scalar(), "expected a list",
                "3 or 6 entries, each strain or stress");
    std::vector<bool> stress;
    for (const Section& c : control.items()) {
      const std::string s = c.scalar();
      if (s != "strain" && s != "stress")
        throw InputError(c.where(), c.path(), s, "unknown control", "strain or stress");
      stress.push_back(s == "stress");
    }
    if (stress.size() != 3 && stress.size() != 6)
      item.fail("control", fmt::format("<{} entries>", stress.size()), "wrong number of entries",
                "3 (principal axes) or 6 (Voigt components)");
    const std::vector<double> change = item.reals("change", stress.size());
    Stage s = mixed_stage(stress, change, int(v.integer("increments")));
    values.push_back(std::move(v));
    return s;
  }
  item.fail("type", type, "unknown stage type", "one of: " + join(kinds()));
}

} // namespace

const ParamTable& element_initial_param_table() {
  static const ParamTable t(
      "initial", "Isotropic initial state of the element test (on or inside the yield surface).",
      {
          positive("p0", "Pa", std::nullopt, "initial mean effective stress"),
          real("ocr", "-", 1.0, 1.0, inf,
               "isotropic overconsolidation ratio pc0 / p0 (give ocr or pc0, not both)"),
          real("pc0", "Pa", 0.0, 0.0, inf,
               "initial preconsolidation pressure; 0: pc0 = ocr p0 (give ocr or pc0)"),
          real("e0", "-", std::nullopt, 0.0, 10.0, "initial void ratio", true),
      });
  return t;
}

const ParamTable& driver_param_table() {
  static const ParamTable t(
      "driver",
      "Element-test driver: Newton on the stage conditions per increment, with cut-backs "
      "(docs/element-test.md).",
      {
          real("tolerance", "-", 1e-9, 1e-14, 1e-3,
               "residual of each stage condition relative to its scale (stress or strain "
               "increment)"),
          integer("max_iterations", 25, 1, 1000, "Newton iterations per increment"),
          integer("max_cuts", 30, 0, 60,
                  "halvings of an increment before the stage stops with a status"),
          real("max_strain_increment", "-", 0.05, 0.0, 1.0,
               "largest change of a strain component in one increment (larger: cut)", true),
      });
  return t;
}

const std::vector<const ParamTable*>& stage_param_tables() {
  static const std::vector<const ParamTable*> v = [] {
    const auto& T = tables();
    return std::vector<const ParamTable*>{
        &T.isotropic,   &T.oedometric, &T.drained_triaxial, &T.undrained_triaxial, &T.constant_p,
        &T.stress_path, &T.mixed,      &T.simple_shear};
  }();
  return v;
}

ElementTestSetup read_element_test(const InputFile& input) {
  ElementTestSetup s;
  const Section root = input.root();
  root.only_keys({"material", "integrator", "driver", "initial", "stages"});

  // The material through the registry (model.hpp): its `model` key chooses the table.
  ParamValues mat = read_material(root.child("material"));
  const MaterialModel& model = material_model(model_name(mat));
  if (!model.uses_integrator && root.has("integrator"))
    root.child("integrator")
        .fail("", "", "not used by material.model: " + model.name, "remove the integrator section");
  ParamValues integ = root.has("integrator")
                          ? root.child("integrator").read(integrator_param_table())
                          : integrator_param_table().defaults();
  s.integrator = step_options_from(integ);
  s.material = model.build(mat, s.integrator);
  s.values.push_back(std::move(mat));
  if (model.uses_integrator) s.values.push_back(std::move(integ));

  ParamValues drv = root.has("driver") ? root.child("driver").read(driver_param_table())
                                       : driver_param_table().defaults();
  s.driver.tolerance = drv.real("tolerance");
  s.driver.max_iterations = int(drv.integer("max_iterations"));
  s.driver.max_cuts = int(drv.integer("max_cuts"));
  s.driver.max_strain_increment = drv.real("max_strain_increment");
  s.values.push_back(std::move(drv));

  ParamValues ini = root.child("initial").read(element_initial_param_table());
  s.p0 = ini.real("p0");
  s.e0 = ini.real("e0");
  ini.require(!(ini.given("ocr") && ini.given("pc0")), "pc0", "ocr and pc0 are both given",
              "one of them");
  s.pc0 = ini.given("pc0") ? ini.real("pc0") : ini.real("ocr") * s.p0;
  ini.require(s.pc0 >= s.p0, "pc0", "the initial state lies outside the yield surface",
              fmt::format("pc0 >= p0 (= {})", s.p0));
  s.values.push_back(std::move(ini));

  const Section stages = root.child("stages");
  const auto items = stages.items();
  if (items.empty())
    throw InputError(stages.where(), stages.path(), "<empty list>", "no stages",
                     "a list of one or more stages");
  for (const Section& item : items)
    s.stages.push_back(read_stage(item, s.values));
  return s;
}

MaterialState initial_state(const ElementTestSetup& s) {
  return s.material->isotropic_state(s.p0, s.pc0, s.e0);
}

StepFunction mcc_step_function(const MccParameters& par, const StepOptions& opt) {
  return [par, opt](const MaterialState& start, const Vec6& d_eps) {
    return mcc_step(par, opt, start, d_eps);
  };
}

const std::string& element_test_demo_input() {
  static const std::string text =
      R"(# clastic element-test demo: a crushable sand at MPa pressures (docs/element-test.md).
# Normally consolidated at 5 MPa, compressed isotropically to 40 MPa and unloaded to 20 MPa
# (OCR 2, as the DEM samples of the seed paper), then probed: drained triaxial compression
# through yield towards the critical state, unloading of the deviator, and an undrained probe of
# the now heavily overconsolidated sample.
material:
  M: 1.25          # phi_cs about 31 deg (seed paper, path g)
  lambda: 0.2
  kappa: 0.02
  elasticity: constant_poisson
  nu: 0.25
integrator:
  scheme: implicit
initial:
  p0: 5.0e6
  ocr: 1.0
  e0: 0.85
stages:
  - {type: isotropic, until: p, value: 40.0e6, increments: 100}
  - {type: isotropic, until: p, value: 20.0e6, increments: 50}
  - {type: drained_triaxial, until: eps_a, value: 0.15, increments: 300}
  - {type: drained_triaxial, until: q, value: 0.0, increments: 50}
  - {type: undrained_triaxial, until: eps_a, value: 0.10, increments: 300}
)";
  return text;
}

} // namespace clastic::constitutive
