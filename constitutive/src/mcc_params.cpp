// Declared parameters of Modified Cam Clay and its integrators (docs/parameters.md).
#include "clastic/constitutive/mcc.hpp"

#include "clastic/core/error.hpp"
#include "model_cam_clay.hpp"

#include <limits>

namespace clastic::constitutive {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

std::vector<ParamSpec> cam_clay_param_specs(const std::string& model, bool extended) {
  std::vector<ParamSpec> specs = {
      choice("model", material_model_names(), model, "material model"),
      real("M", "-", 1.25, 0.0, 3.0,
           extended ? "critical state stress ratio q/p in compression (the plastic potential's "
                      "aspect ratio)"
                    : "critical state stress ratio q/p in compression",
           true),
  };
  if (extended) {
    ParamSpec my = real("M_yield", "-", std::nullopt, 0.0, 3.0,
                        "aspect ratio of the yield ellipse; absent: equal to M (associated "
                        "flow, MCC); otherwise the flow follows the potential at M",
                        true);
    my.same_as = "M";
    specs.push_back(my);
    specs.push_back(choice("compression", {"v_ln_p", "ln_e_ln_p"}, "v_ln_p",
                           "normal compression and swelling lines straight in v - ln p (lambda, "
                           "kappa) or in ln e - ln p (lambda_e, kappa_e; McDowell & Bolton 1998)"));
  }
  specs.push_back(
      real("lambda", "-", 0.2, 0.0, 2.0, "slope of the normal compression line in v - ln p", true));
  specs.push_back(
      real("kappa", "-", 0.02, 0.0, 2.0, "slope of unload-reload lines in v - ln p", true));
  if (extended) {
    specs.push_back(real("lambda_e", "-", 0.15, 0.0, 2.0,
                         "slope of the normal compression line in ln e - ln p (compression: "
                         "ln_e_ln_p)",
                         true));
    specs.push_back(real("kappa_e", "-", 0.02, 0.0, 2.0,
                         "slope of unload-reload lines in ln e - ln p (compression: ln_e_ln_p)",
                         true));
  }
  const std::vector<ParamSpec> rest = {
      choice("elasticity", {"constant_poisson", "constant_shear", "hyperelastic"},
             "constant_poisson",
             "elastic law: K = v p / kappa with constant nu or constant G, or the "
             "energy-conserving Houlsby (1985) potential"),
      real("nu", "-", 0.25, -1.0, 0.5, "Poisson ratio (elasticity: constant_poisson)", true, true),
      positive("G", "Pa", 5e7, "shear modulus (elasticity: constant_shear)"),
      positive("g_ratio", "-", 50.0,
               "Houlsby (1985) potential: G = g_ratio p_bar, p_bar = p_ref exp(eps_v^e / "
               "kappa*) (elasticity: hyperelastic)"),
      positive("kappa_star", "-", 0.01,
               "Houlsby (1985) potential: d eps_v^e / d ln p at q = 0, the unload-reload "
               "slope in ln v - ln p (Butterfield 1979), about kappa / v (elasticity: "
               "hyperelastic)"),
      positive("p_floor", "Pa", 1.0,
               "smallest mean stress carried (tension/apex policy, docs/constitutive.md)"),
      positive("pc_floor", "Pa", 2.0,
               "softening floor on the preconsolidation pressure; must exceed p_floor"),
  };
  specs.insert(specs.end(), rest.begin(), rest.end());
  return specs;
}

const ParamTable& mcc_param_table() {
  static const ParamTable t(
      "material",
      "Modified Cam Clay (Roscoe & Burland 1968). Defaults are a crushable sand at MPa "
      "pressures: M from phi_cs = 31 deg (seed paper), lambda and kappa of the order reported "
      "for crushable sands in e - ln p.",
      cam_clay_param_specs("mcc", false));
  return t;
}

MccParameters mcc_parameters_from(const ParamValues& v) {
  MccParameters p;
  p.M = v.real("M");
  // The extended keys of breakage_cam_clay (absent from the mcc table).
  const bool extended = v.has("compression");
  if (extended) {
    if (v.given("M_yield")) p.M_yield = v.real("M_yield");
    p.compression = v.text("compression") == "v_ln_p" ? Compression::VLnP : Compression::LnELnP;
  }
  const bool log_e = p.compression == Compression::LnELnP;
  const auto only_law = [&](const char* name, bool used, const char* law) {
    v.require(!v.given(name) || used, name, "not used by compression: " + v.text("compression"),
              std::string("remove it, or set compression: ") + law);
  };
  p.lambda = v.real("lambda");
  p.kappa = v.real("kappa");
  if (extended) {
    only_law("lambda", !log_e, "v_ln_p");
    only_law("kappa", !log_e, "v_ln_p");
    only_law("lambda_e", log_e, "ln_e_ln_p");
    only_law("kappa_e", log_e, "ln_e_ln_p");
    p.lambda_e = v.real("lambda_e");
    p.kappa_e = v.real("kappa_e");
  }
  if (log_e)
    v.require(p.lambda_e > p.kappa_e, "lambda_e", "must exceed kappa_e",
              "lambda_e > kappa_e (= " + std::to_string(p.kappa_e) + ")");
  else
    v.require(p.lambda > p.kappa, "lambda", "must exceed kappa",
              "lambda > kappa (= " + std::to_string(p.kappa) + ")");
  const auto& el = v.text("elasticity");
  p.elasticity = el == "constant_poisson" ? Elasticity::ConstantPoisson
                 : el == "constant_shear" ? Elasticity::ConstantShear
                                          : Elasticity::Hyperelastic;
  // The Houlsby potential is written in ln v (kappa*): it has no ln e - ln p form here.
  if (log_e)
    v.require(p.elasticity != Elasticity::Hyperelastic, "elasticity",
              "hyperelastic has no ln e - ln p form", "constant_poisson or constant_shear");
  // A parameter that the chosen elasticity does not use is an error, never silently ignored.
  const auto only_for = [&](const char* name, Elasticity e, const char* e_name) {
    v.require(!v.given(name) || p.elasticity == e, name, "not used by elasticity: " + el,
              std::string("remove it, or set elasticity: ") + e_name);
  };
  only_for("nu", Elasticity::ConstantPoisson, "constant_poisson");
  only_for("G", Elasticity::ConstantShear, "constant_shear");
  only_for("g_ratio", Elasticity::Hyperelastic, "hyperelastic");
  only_for("kappa_star", Elasticity::Hyperelastic, "hyperelastic");
  p.nu = v.real("nu");
  p.G = v.real("G");
  p.g_ratio = v.real("g_ratio");
  p.p_floor = v.real("p_floor");
  p.kappa_star = v.real("kappa_star");
  p.pc_floor = v.real("pc_floor");
  // The apex state p_floor I must lie inside the smallest ellipse (docs/constitutive.md).
  v.require(p.pc_floor > p.p_floor, "pc_floor", "must exceed p_floor",
            "pc_floor > p_floor (= " + std::to_string(p.p_floor) + ")");
  return p;
}

MaterialModel mcc_model() {
  MaterialModel m;
  m.name = "mcc";
  m.doc = "Modified Cam Clay (Roscoe & Burland 1968)";
  m.table = &mcc_param_table;
  m.build = [](const ParamValues& v, const StepOptions& opt) -> MaterialPtr {
    return std::make_shared<detail::CamClayMaterial>("mcc", mcc_parameters_from(v), opt,
                                                     std::nullopt);
  };
  return m;
}

const ParamTable& integrator_param_table() {
  static const ParamTable t =
      ParamTable(
          "integrator", "Stress integration at the material point (docs/constitutive.md).",
          {
              choice("scheme", {"implicit", "explicit"}, "implicit",
                     "implicit closest-point return (Borja & Lee 1990) or explicit modified "
                     "Euler with error control (Sloan et al. 2001)"),
              real("tolerance", "-", 1e-8, 1e-14, 0.1,
                   "explicit: relative local error STOL; implicit: relative residual tolerance",
                   true, false),
              integer("max_iterations", 25, 1, 1000, "implicit: local Newton iterations"),
              integer("max_substeps", 100000, 1, 100000000, "explicit: substeps before failing"),
              real("drift_tolerance", "-", 1e-9, 1e-15, 1e-2,
                   "explicit: accepted |f| / (M pc)^2 after drift correction", true, false),
          })
          // `method` is the glossary's optimisation method of a calibration start.
          .renamed("method", "scheme");
  return t;
}

StepOptions step_options_from(const ParamValues& v) {
  StepOptions o;
  o.integrator = v.text("scheme") == "implicit" ? Integrator::Implicit : Integrator::Explicit;
  o.tolerance = v.real("tolerance");
  o.max_iterations = static_cast<int>(v.integer("max_iterations"));
  o.max_substeps = static_cast<int>(v.integer("max_substeps"));
  o.drift_tolerance = v.real("drift_tolerance");
  return o;
}

} // namespace clastic::constitutive
