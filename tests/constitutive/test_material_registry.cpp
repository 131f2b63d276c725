// The material-model registry (model.hpp): dispatch on `model`, every model's table, values
// from a name-to-value map through the same checks as a file, the declared defaults in one
// place, and the bad inputs of breakage Cam Clay (file:line, key, value, what is allowed).
#include "clastic/constitutive/breakage.hpp"
#include "clastic/constitutive/element_test_io.hpp"
#include "clastic/constitutive/model.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace clastic;
using namespace clastic::constitutive;

namespace {

/// The message of the InputError that reading and building `yaml`'s material throws.
std::string error_of(const std::string& yaml) {
  try {
    const auto f = InputFile::parse(yaml, "mat.yaml");
    (void)build_material(read_material(f->root().child("material")));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& yaml, const std::vector<std::string>& parts) {
  const std::string msg = error_of(yaml);
  ASSERT_FALSE(msg.empty()) << "no error for:\n" << yaml;
  for (const auto& p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << p << "\n in: " << msg;
}

std::string map_error(const std::string& model, const std::map<std::string, double>& reals,
                      const std::map<std::string, std::string>& texts = {}) {
  try {
    (void)build_material(material_values(model, reals, texts, "optimiser"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(MaterialRegistry, EveryModelBuildsFromItsDefaultsAndNamesItsInternals) {
  ASSERT_EQ(material_model_names(),
            (std::vector<std::string>{"mcc", "breakage_cam_clay", "linear_elastic"}));
  for (const auto& m : material_models()) {
    const ParamValues v = m.table().defaults();
    EXPECT_EQ(model_name(v), m.name);
    const MaterialPtr mat = build_material(v);
    EXPECT_EQ(mat->model(), m.name);
    EXPECT_LE(mat->internals().size(), std::size_t(kMaxInternal));
  }
  EXPECT_EQ(build_material(material_model("mcc").table().defaults())->internals().size(), 1u);
  const auto ivs =
      build_material(material_model("breakage_cam_clay").table().defaults())->internals();
  ASSERT_EQ(ivs.size(), 2u);
  EXPECT_EQ(ivs[0].name, "pc");
  EXPECT_EQ(ivs[1].name, "breakage");
}

// The MCC defaults are declared once (mcc_default): the table's defaults and MccParameters{}
// agree field by field.
TEST(MaterialRegistry, MccDefaultsAreDeclaredOnce) {
  const MccParameters a = mcc_parameters_from(mcc_param_table().defaults());
  const MccParameters b{};
  EXPECT_EQ(a.M, b.M);
  EXPECT_EQ(a.lambda, b.lambda);
  EXPECT_EQ(a.kappa, b.kappa);
  EXPECT_EQ(a.nu, b.nu);
  EXPECT_EQ(a.G, b.G);
  EXPECT_EQ(a.g_ratio, b.g_ratio);
  EXPECT_EQ(a.kappa_star, b.kappa_star);
  EXPECT_EQ(a.p_floor, b.p_floor);
  EXPECT_EQ(a.pc_floor, b.pc_floor);
  EXPECT_FALSE(a.M_yield.has_value());
  const MccParameters c =
      mcc_parameters_from(breakage_cam_clay_param_table().defaults()); // the extended table
  EXPECT_EQ(c.lambda_e, b.lambda_e);
  EXPECT_EQ(c.kappa_e, b.kappa_e);
  EXPECT_EQ(yield_ratio(c), c.M); // M_yield absent: equal to M
}

TEST(MaterialRegistry, UnknownModelListsTheRegisteredOnes) {
  expect_error("material:\n  model: cam_clay\n", {"mat.yaml:2", "material.model", "cam_clay",
                                                  "mcc, breakage_cam_clay, linear_elastic"});
  const std::string msg = map_error("cam_clay", {});
  EXPECT_NE(msg.find("mcc, breakage_cam_clay"), std::string::npos) << msg;
}

TEST(MaterialRegistry, ValuesFromAMapPassTheDeclaredBoundsAndRelations) {
  // A good set builds, and is the same material as the file's.
  const auto f = InputFile::parse("material: {model: breakage_cam_clay, M: 1.2, M_yield: 0.9, "
                                  "lambda: 0.18, kappa: 0.03, n_B: 0.8}\n",
                                  "mat.yaml");
  const MaterialPtr from_file = build_material(read_material(f->root().child("material")));
  const MaterialPtr from_map = build_material(material_values(
      "breakage_cam_clay",
      {{"M", 1.2}, {"M_yield", 0.9}, {"lambda", 0.18}, {"kappa", 0.03}, {"n_B", 0.8}}));
  const MaterialState s0 = from_file->isotropic_state(1e6, 2e6, 0.7);
  Vec6 d;
  d << 4e-3, -1e-3, -1e-3, 0, 0, 0;
  MaterialState a = s0, b = from_map->isotropic_state(1e6, 2e6, 0.7);
  for (int i = 0; i < 30; ++i) {
    a = from_file->step(a, d).state;
    b = from_map->step(b, d).state;
  }
  EXPECT_EQ(a.stress, b.stress);
  EXPECT_EQ(a.internal, b.internal);
  // Each bad value is an error naming the parameter, the value and what is allowed.
  const auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  std::string m = map_error("mcc", {{"Mx", 1.0}});
  EXPECT_TRUE(has(m, "material.Mx") && has(m, "unknown parameter") && has(m, "lambda")) << m;
  m = map_error("mcc", {{"M", std::numeric_limits<double>::quiet_NaN()}});
  EXPECT_TRUE(has(m, "material.M") && has(m, "not a finite number")) << m;
  m = map_error("mcc", {{"M", std::numeric_limits<double>::infinity()}});
  EXPECT_TRUE(has(m, "not a finite number")) << m;
  m = map_error("mcc", {{"lambda", -0.1}});
  EXPECT_TRUE(has(m, "material.lambda") && has(m, "out of range") && has(m, "(0, 2]")) << m;
  m = map_error("mcc", {{"lambda", 0.01}, {"kappa", 0.02}}); // the relation check of build
  EXPECT_TRUE(has(m, "optimiser") && has(m, "material.lambda") && has(m, "must exceed kappa")) << m;
  m = map_error("mcc", {}, {{"elasticity", "plastic"}});
  EXPECT_TRUE(has(m, "material.elasticity") && has(m, "constant_poisson")) << m;
  m = map_error("mcc", {{"elasticity", 1.0}});
  EXPECT_TRUE(has(m, "not a numeric parameter")) << m;
}

TEST(MaterialRegistry, BreakageCamClayBadInputs) {
  const std::string head = "material:\n  model: breakage_cam_clay\n";
  expect_error(head + "  M_yield: 0\n", {"mat.yaml:3", "material.M_yield", "(0, 3]"});
  expect_error(head + "  M_yield: -1\n", {"mat.yaml:3", "material.M_yield", "out of range"});
  expect_error(head + "  n_B: 0\n", {"mat.yaml:3", "material.n_B", "(0, inf)"});
  expect_error(head + "  B0: 1\n", {"mat.yaml:3", "material.B0", "[0, 1)"});
  expect_error(head + "  B0: -0.1\n", {"mat.yaml:3", "material.B0", "[0, 1)"});
  expect_error(head + "  p_B: .nan\n", {"mat.yaml:3", "material.p_B", "not a finite number"});
  expect_error(head + "  compression: ln_e_ln_p\n  lambda_e: 0.01\n  kappa_e: 0.02\n",
               {"mat.yaml:4", "material.lambda_e", "must exceed kappa_e"});
  expect_error(head + "  compression: ln_e_ln_p\n  lambda: 0.2\n",
               {"mat.yaml:4", "material.lambda", "not used by compression: ln_e_ln_p"});
  expect_error(head + "  lambda_e: 0.2\n",
               {"mat.yaml:3", "material.lambda_e", "not used by compression: v_ln_p"});
  expect_error(head + "  compression: ln_e_ln_p\n  elasticity: hyperelastic\n",
               {"mat.yaml:4", "material.elasticity", "constant_poisson or constant_shear"});
  expect_error(head + "  breakage_law: none\n  n_B: 0.5\n",
               {"mat.yaml:4", "material.n_B", "breakage_law: none"});
  expect_error(head + "  compression: v_ln_q\n", {"mat.yaml:3", "v_ln_p, ln_e_ln_p"});
  // mcc has none of the extended keys.
  expect_error("material:\n  model: mcc\n  M_yield: 1.0\n", {"mat.yaml:3", "unknown key"});
}

// An element-test input with the breakage model: the record carries its internal variables.
TEST(MaterialRegistry, ElementTestWithTheBreakageModel) {
  const auto in =
      InputFile::parse("material: {model: breakage_cam_clay, M_yield: 1.0, p_B: 1.8e8,"
                       " n_B: 0.7}\n"
                       "initial: {p0: 1.0e6, e0: 0.6}\n"
                       "stages:\n"
                       "  - {type: isotropic, until: p, value: 4.0e7, increments: 50}\n",
                       "breakage.yaml");
  const ElementTestSetup setup = read_element_test(*in);
  const ElementTestResult r =
      run_element_test(*setup.material, initial_state(setup), setup.stages, setup.driver);
  ASSERT_TRUE(r.completed());
  const auto names = element_test_series_names(r);
  ASSERT_NE(std::find(names.begin(), names.end(), "breakage"), names.end());
  const auto B = element_test_series(r, "breakage");
  const auto pc = element_test_series(r, "pc");
  const auto p = element_test_series(r, "p");
  const BreakageLaw law{true, 0.0, 1.8e8, 0.7};
  for (std::size_t i = 0; i < B.size(); ++i) {
    EXPECT_NEAR(B[i], 1 - std::exp(-std::pow(pc[i] / 1.8e8, 0.7)), 1e-14);
    EXPECT_NEAR(pc[i], p[i], 1e-9 * p[i]); // normally consolidated: pc = p (driver tolerance)
  }
  EXPECT_NEAR(B.back(), breakage_at(law, 40e6), 1e-9);
}
