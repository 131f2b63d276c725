// Axisymmetric 2-D (x = r, y = z): the hoop strain u_r / r in the strain and 2 pi r in every
// integral. Checked against the closed form of an elastic thick-walled sphere under internal
// pressure (the quarter annulus rotated about y) and, with MCC, the homogeneous cylinder
// against the element-test driver (drained, and constant p through a control).
#include "fem_test_util.hpp"

#include "clastic/constitutive/element_test.hpp"
#include "clastic/constitutive/mcc.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace clastic;
using namespace clastic::fem;
using namespace clastic::fem::test;
using constitutive::Vec6;

namespace {

constexpr double E = 1e8, nu = 0.3;

// Thick-walled sphere a <= R <= b, internal pressure P (Timoshenko & Goodier, Theory of
// Elasticity, 3rd ed., sec. 136):
//   u_R = alpha R + beta / R^2,  alpha = (1 - 2 nu) P a^3 / (E (b^3 - a^3)),
//                                beta  = (1 + nu) P a^3 b^3 / (2 E (b^3 - a^3)).
struct Sphere {
  double a = 0.1, b = 0.2, P = 1e5;
  double alpha() const { return (1 - 2 * nu) * P * a * a * a / (E * (b * b * b - a * a * a)); }
  double beta() const {
    return (1 + nu) * P * a * a * a * b * b * b / (2 * E * (b * b * b - a * a * a));
  }
  /// Mean of u_x = u_R on the equatorial plane y = 0 with the axisymmetric weight 2 pi r:
  /// int_a^b u r dr / ((b^2 - a^2) / 2).
  double mean_ux_y0() const {
    return (alpha() * (b * b * b - a * a * a) / 3 + beta() * std::log(b / a)) /
           ((b * b - a * a) / 2);
  }
  /// ||u||_L2 over the upper half shell: 2 pi int_a^b u_R^2 R^2 dR.
  double u_l2() const {
    const double al = alpha(), be = beta();
    const double I = al * al * (std::pow(b, 5) - std::pow(a, 5)) / 5 + al * be * (b * b - a * a) +
                     be * be * (1 / a - 1 / b);
    return std::sqrt(2 * std::numbers::pi * I);
  }
};

struct SphereResult {
  double err_mean, err_l2;
  long dofs;
};

SphereResult run_sphere(int degree, int refinements) {
  const Sphere S;
  const std::string yaml = fmt::format(
      "mesh: {{dim: 2, axisymmetric: true, degree: {}, shape: quarter_ring, inner_radius: {}, "
      "outer_radius: {}, refinements: {}}}\n"
      "material: {{model: linear_elastic, E: {}, nu: {}}}\n"
      "loading: {{load_factor_end: 1, load_step: 1, load_step_max: 1}}\n"
      "output: {{monitor_face: y0, monitor_component: x}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: inner, kind: pressure, rate: {}}}\n",
      degree, S.a, S.b, refinements, E, nu, S.P);
  const auto rep = run_yaml(yaml);
  EXPECT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const auto& s = rep.steps.back();
  return {std::abs(-s.settlement - S.mean_ux_y0()) / S.mean_ux_y0(),
          std::abs(s.u_l2 - S.u_l2()) / S.u_l2(), rep.n_dofs};
}

} // namespace

// The same orders as the plane-strain Lame tests (O(h^(k+1)) for displacement functionals of
// a smooth solution on a mapping of degree k), now with the hoop strain and the 2 pi r weight:
// a missing hoop term or weight gives an O(1) error, not a slower rate.
TEST(FemAxisym, ThickSphereQ2ConvergesAtThirdOrder) {
  std::vector<SphereResult> res;
  for (int r = 0; r < 5; ++r)
    res.push_back(run_sphere(2, r));
  for (std::size_t i = 0; i < res.size(); ++i)
    std::printf("sphere Q2 refinement %zu: dofs %ld, error mean u_x %.3e, error ||u|| %.3e\n", i,
                res[i].dofs, res[i].err_mean, res[i].err_l2);
  for (std::size_t i = 1; i < res.size(); ++i)
    EXPECT_GT(std::log2(res[i - 1].err_mean / res[i].err_mean), 2.7) << "refinement " << i;
  EXPECT_LT(res.back().err_mean, 1e-5);
  EXPECT_LT(res.back().err_l2, 1e-5);
}

TEST(FemAxisym, ThickSphereQ1ConvergesAtSecondOrder) {
  std::vector<SphereResult> res;
  for (int r = 1; r < 5; ++r)
    res.push_back(run_sphere(1, r));
  for (std::size_t i = 0; i < res.size(); ++i)
    std::printf("sphere Q1 refinement %zu: dofs %ld, error mean u_x %.3e, error ||u|| %.3e\n",
                i + 1, res[i].dofs, res[i].err_mean, res[i].err_l2);
  for (std::size_t i = 1; i < res.size(); ++i)
    EXPECT_GT(std::log2(res[i - 1].err_mean / res[i].err_mean), 1.7) << "refinement " << i;
  EXPECT_LT(res.back().err_mean, 1e-3);
}

namespace {

constexpr double p0 = 1e5, ocr = 1.5, e0 = 0.6;

/// The axisymmetric cylinder (radius 1, half height 1; y0 the mid-plane), axial y displaced by
/// -ea ly over the run, the mantle x1 under `lateral` (a boundary item or a control).
std::string cylinder(int n, double ea, const std::string& lateral, bool control) {
  return fmt::format(
      "mesh: {{dim: 2, axisymmetric: true, degree: 2, nx: 2, ny: 2}}\n"
      "material: {{model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}}\n"
      "initial_stress: {{kind: isotropic, p0: {}, ocr: {}, e0: {}}}\n"
      "loading: {{load_factor_end: 1, load_step: {}, load_step_max: {}, growth: 1}}\n"
      "solver: {{tolerance: 1.0e-12}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: y1, kind: displacement, component: y, rate: {}}}\n"
      "{}{}\n",
      p0, ocr, e0, 1.0 / n, 1.0 / n, -ea, control ? "controls:\n  - " : "  - ", lateral);
}

/// The driver's axial x, lateral y z in FE order (r, z = axial, theta): (s1, s0, s2, 0, 0, 0).
Vec6 as_axisym(const Vec6& d) {
  Vec6 v = Vec6::Zero();
  v << d[1], d[0], d[2], 0, 0, 0;
  return v;
}

void expect_driver(const FemReport& rep, const constitutive::Stage& stage) {
  constitutive::MccParameters par;
  par.M = 1.25, par.lambda = 0.2, par.kappa = 0.02, par.nu = 0.25;
  const constitutive::StepOptions opt;
  Vec6 s0 = Vec6::Zero();
  s0.head<3>().setConstant(p0);
  const auto initial = constitutive::mcc_state_from_stress(par, s0, ocr * p0, 1 + e0);
  const constitutive::StepFunction law = [&](const constitutive::MaterialState& s, const Vec6& de) {
    return constitutive::mcc_step(par, opt, s, de);
  };
  constitutive::DriverOptions dopt;
  dopt.tolerance = 1e-12;
  const auto ref = constitutive::run_element_test(law, initial, {stage}, dopt);
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  ASSERT_TRUE(ref.completed());
  ASSERT_EQ(ref.steps.size(), rep.steps.size());
  for (std::size_t i = 1; i < ref.steps.size(); ++i) {
    const auto sig = as_axisym(ref.steps[i].sigma), eps = as_axisym(ref.steps[i].eps);
    // 1e-8 relative, as the 3-D specimen (FE Newton 1e-12, driver 1e-12).
    EXPECT_LT((rep.steps[i].stress - sig).norm() / sig.norm(), 1e-8) << "step " << i;
    EXPECT_LT((rep.steps[i].strain - eps).norm() / eps.norm(), 1e-8) << "step " << i;
    EXPECT_NEAR(rep.steps[i].internal[0], ref.steps[i].internal[0], 1e-8 * ref.steps[i].internal[0])
        << "step " << i;
    EXPECT_LT(rep.steps[i].stress_spread, 1e-8 * p0) << "step " << i;
  }
  EXPECT_GT(rep.steps.back().yielded_fraction, 0.99);
}

} // namespace

TEST(FemAxisym, DrainedCylinderEqualsElementTestDriver) {
  const int n = 20;
  const double ea = 0.05;
  const auto rep =
      run_yaml(cylinder(n, ea, fmt::format("{{face: x1, kind: pressure, value: {}}}", p0), false));
  expect_driver(rep, constitutive::drained_triaxial_stage(constitutive::Target::EpsA, ea, n));
}

TEST(FemAxisym, ConstantPCylinderEqualsElementTestDriver) {
  const int n = 20;
  const double ea = 0.05;
  const auto rep = run_yaml(
      cylinder(n, ea, fmt::format("{{faces: [x1], hold: p, axial: y, pressure0: {}}}", p0), true));
  expect_driver(rep, constitutive::constant_p_stage(constitutive::Target::EpsA, ea, n));
}

TEST(FemAxisym, AxisNeedsZeroRadialDisplacement) {
  const auto m = input_error("mesh: {dim: 2, axisymmetric: true}\n"
                             "material: {model: linear_elastic}\n"
                             "boundary:\n"
                             "  - {face: y0, kind: displacement, component: y}\n");
  EXPECT_NE(m.find("u_r = 0"), std::string::npos) << m;
  const auto m3 =
      input_error("mesh: {dim: 3, axisymmetric: true}\nmaterial: {model: linear_elastic}\n");
  EXPECT_NE(m3.find("dim: 2"), std::string::npos) << m3;
}
