// Linear-elastic verification of the FE solver: the patch test on distorted meshes and the
// thick-walled cylinder under internal pressure (Lame), with its convergence under refinement.
#include "fem_test_util.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace clastic::fem;
using namespace clastic::fem::test;

namespace {

constexpr double E = 1e7, nu = 0.3;

// Patch test (Irons): rollers on x0, y0 (, z0), uniform pressures on the opposite faces. The
// exact solution is a uniform stress diag(P) and a linear displacement, which any conforming
// element reproduces exactly on any mesh; so the stress must be uniform at every quadrature
// point and u must match to round-off (the Krylov tolerance 1e-12 bounds the error), for
// distorted interior vertices.
void patch_test(int dim, int degree) {
  const double P[3] = {1e5, 2e5, 3e5};
  std::string bcs = "  - {face: x0, kind: displacement, component: x}\n"
                    "  - {face: y0, kind: displacement, component: y}\n"
                    "  - {face: x1, kind: pressure, rate: 1.0e5}\n"
                    "  - {face: y1, kind: pressure, rate: 2.0e5}\n";
  if (dim == 3)
    bcs += "  - {face: z0, kind: displacement, component: z}\n"
           "  - {face: z1, kind: pressure, rate: 3.0e5}\n";
  const std::string yaml =
      fmt::format("mesh: {{dim: {}, degree: {}, nx: 3, ny: 3{}, distortion: 0.3, seed: 7}}\n"
                  "material: {{model: linear_elastic, E: {}, nu: {}}}\n"
                  "loading: {{load_factor_end: 1, load_step: 1, load_step_max: 1}}\n"
                  "output: {{monitor_face: x1}}\n"
                  "boundary:\n{}",
                  dim, degree, dim == 3 ? ", nz: 3" : "", E, nu, bcs);
  const auto rep = run_yaml(yaml);
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const auto& s = rep.steps.back();

  // Exact strains (compression positive); plane strain: sigma_zz = nu (sigma_xx + sigma_yy).
  double sig[3] = {P[0], P[1], dim == 3 ? P[2] : nu * (P[0] + P[1])};
  double eps[3];
  for (int i = 0; i < 3; ++i)
    eps[i] = (sig[i] - nu * (sig[(i + 1) % 3] + sig[(i + 2) % 3])) / E;
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(s.stress[i], sig[i], 1e-9 * P[2]) << "component " << i;
  for (int i = 3; i < 6; ++i)
    EXPECT_NEAR(s.stress[i], 0.0, 1e-9 * P[2]);
  EXPECT_LT(s.stress_spread, 1e-8 * P[2]);
  // ||u||_L2^2 over the unit box for u_i = -eps_i x_i: sum eps_i^2 / 3.
  double u2 = 0;
  for (int i = 0; i < dim; ++i)
    u2 += eps[i] * eps[i] / 3;
  EXPECT_NEAR(s.u_l2, std::sqrt(u2), 1e-9 * std::sqrt(u2));
  EXPECT_NEAR(s.settlement, eps[0], 1e-9 * std::abs(eps[0]));
  EXPECT_NEAR(s.load, P[0], 1e-9 * P[0]); // unit face
}

} // namespace

TEST(FemPatch, PlaneStrainQ1) {
  patch_test(2, 1);
}
TEST(FemPatch, PlaneStrainQ2) {
  patch_test(2, 2);
}
TEST(FemPatch, ThreeDQ1) {
  patch_test(3, 1);
}
TEST(FemPatch, ThreeDQ2) {
  patch_test(3, 2);
}

namespace {

// Thick-walled cylinder (plane strain) under internal pressure P, outer surface free
// (Lame 1852; Timoshenko & Goodier 1951, sec. 28):
//   sigma_r = A - B / r^2, sigma_t = A + B / r^2 (tension positive),
//   A = P a^2 / (b^2 - a^2), B = P a^2 b^2 / (b^2 - a^2),
//   u_r = (1 + nu) / E [(1 - 2 nu) A r + B / r].
struct Lame {
  double a = 0.1, b = 0.2, P = 1e5;
  double A() const { return P * a * a / (b * b - a * a); }
  double B() const { return P * a * a * b * b / (b * b - a * a); }
  double alpha() const { return (1 + nu) / E * (1 - 2 * nu) * A(); }
  double beta() const { return (1 + nu) / E * B(); }
  /// Mean of u_x = u_r(x) along the symmetry face y = 0, a <= x <= b.
  double mean_ux_y0() const {
    return (alpha() * (b * b - a * a) / 2 + beta() * std::log(b / a)) / (b - a);
  }
  /// ||u||_L2 over the quarter annulus: pi/2 int_a^b (alpha r + beta / r)^2 r dr.
  double u_l2() const {
    const double I = alpha() * alpha() * (std::pow(b, 4) - std::pow(a, 4)) / 4 +
                     alpha() * beta() * (b * b - a * a) + beta() * beta() * std::log(b / a);
    return std::sqrt(std::numbers::pi / 2 * I);
  }
};

struct LameResult {
  double err_mean, err_l2;
  long dofs;
};

LameResult run_lame(int degree, int refinements) {
  const Lame L;
  const std::string yaml = fmt::format(
      "mesh: {{dim: 2, degree: {}, shape: quarter_ring, inner_radius: {}, outer_radius: {}, "
      "refinements: {}}}\n"
      "material: {{model: linear_elastic, E: {}, nu: {}}}\n"
      "loading: {{load_factor_end: 1, load_step: 1, load_step_max: 1}}\n"
      "output: {{monitor_face: y0, monitor_component: x}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: inner, kind: pressure, rate: {}}}\n",
      degree, L.a, L.b, refinements, E, nu, L.P);
  const auto rep = run_yaml(yaml);
  EXPECT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const auto& s = rep.steps.back();
  // settlement along +x is positive when the face moves along -x: mean u_x = -settlement.
  return {std::abs(-s.settlement - L.mean_ux_y0()) / L.mean_ux_y0(),
          std::abs(s.u_l2 - L.u_l2()) / L.u_l2(), rep.n_dofs};
}

void lame_convergence(int degree, int r0, int n, double min_rate, double max_err) {
  std::vector<LameResult> res;
  for (int r = r0; r < r0 + n; ++r)
    res.push_back(run_lame(degree, r));
  for (std::size_t i = 0; i < res.size(); ++i)
    std::printf("Lame Q%d refinement %zu: dofs %ld, error mean u_x %.3e, error ||u|| %.3e\n",
                degree, r0 + i, res[i].dofs, res[i].err_mean, res[i].err_l2);
  // Observed order from successive halvings of h: log2(e_h / e_h/2).
  for (std::size_t i = 1; i < res.size(); ++i) {
    const double rate = std::log2(res[i - 1].err_mean / res[i].err_mean);
    EXPECT_GT(rate, min_rate) << "mean u_x between refinements " << i - 1 << " and " << i;
  }
  EXPECT_LT(res.back().err_mean, max_err);
  EXPECT_LT(res.back().err_l2, max_err);
}

} // namespace

// Displacement functionals of a smooth solution converge at least like the L2 error,
// O(h^(k+1)) for Qk on a mapping of degree k (Ciarlet 1978); the thresholds leave 0.3 for
// pre-asymptotic meshes.
TEST(FemLame, PlaneStrainQ1ConvergesAtSecondOrder) {
  lame_convergence(1, 1, 4, 1.7, 1e-3);
}
TEST(FemLame, PlaneStrainQ2ConvergesAtThirdOrder) {
  lame_convergence(2, 0, 4, 2.7, 1e-5);
}
