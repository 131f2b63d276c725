// Load stepping and the boundary conditions the other tests do not reach (issue 6, items 2 and
// 3): the load step grows after easy steps; a rejected step is rolled back, leaving nothing in the
// committed history; a geostatic layer is at rest under its own weight and surcharge; a shear
// traction gives the closed-form simple shear.
#include "fem_test_util.hpp"

#include "clastic/constitutive/mcc.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace clastic;
using namespace clastic::fem;
using namespace clastic::fem::test;
using constitutive::Vec6;

namespace {

constexpr double p0 = 1e5, ocr = 1.5, e0 = 0.6;

} // namespace

// After a step of at most easy_iterations Newton iterations the load step grows by `growth` up
// to load_step_max, and the last step is shortened to end at load_factor_end: on an elastic
// problem (every step easy) with load_step 0.1, growth 2, load_step_max 0.4 the steps end at
// load factors 0.1, 0.3, 0.7, 1.0.
TEST(FemStepping, StepGrowsAfterEasySteps) {
  const auto rep =
      run_yaml("mesh: {dim: 2, degree: 1}\n"
               "material: {model: linear_elastic, E: 1.0e8, nu: 0.3}\n"
               "loading: {load_factor_end: 1, load_step: 0.1, load_step_max: 0.4, growth: 2}\n"
               "boundary:\n"
               "  - {face: x0, kind: displacement, component: x}\n"
               "  - {face: y0, kind: displacement, component: y}\n"
               "  - {face: x1, kind: pressure, rate: 1.0e5}\n");
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const std::vector<double> t{0, 0.1, 0.3, 0.7, 1.0};
  ASSERT_EQ(rep.steps.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(rep.steps[i].load_factor, t[i], 1e-14) << "step " << i;
    EXPECT_EQ(rep.steps[i].cutbacks, 0);
  }
}

// A step that a quadrature point rejects is cut and retried from the committed state. The
// trigger: the implicit MCC return allowed a single local Newton iteration (integrator
// max_iterations 1), which succeeds only for small plastic increments, so the run cuts dt
// after yield and, growth 2, tries to grow it again after every easy step, which is rejected
// again (33 of the 34 accepted steps follow a rejected attempt).
// The specimen is homogeneous with every face displacement prescribed (undrained, e_r =
// -e_a / 2), so each accepted step's strain increment is known: the committed states must
// equal a direct mcc_step sequence over the accepted increments only (1e-8 relative, as
// FemMcc.UndrainedSpecimenEqualsMaterialPointSequence). A rejected attempt that left anything
// in the history (a trial state committed, u not restored) would break the sequence.
TEST(FemStepping, RejectedStepsAreRolledBack) {
  const double rate = 0.1; // axial strain per unit pseudo-time
  const auto rep =
      run_yaml(fmt::format("mesh: {{dim: 3, degree: 1, nx: 1, ny: 1, nz: 1}}\n"
                           "material: {{model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}}\n"
                           "integrator: {{scheme: implicit, max_iterations: 1}}\n"
                           "initial_stress: {{kind: isotropic, p0: {}, ocr: {}, e0: {}}}\n"
                           "loading: {{load_factor_end: 0.25, load_step: 0.25, load_step_max: "
                           "0.25, growth: 2, load_step_min: 1.0e-6}}\n"
                           "boundary:\n"
                           "  - {{face: x0, kind: displacement, component: x}}\n"
                           "  - {{face: y0, kind: displacement, component: y}}\n"
                           "  - {{face: z0, kind: displacement, component: z}}\n"
                           "  - {{face: x1, kind: displacement, component: x, rate: {}}}\n"
                           "  - {{face: y1, kind: displacement, component: y, rate: {}}}\n"
                           "  - {{face: z1, kind: displacement, component: z, rate: {}}}\n",
                           p0, ocr, e0, -rate, rate / 2, rate / 2));
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;

  constitutive::MccParameters par;
  par.M = 1.25, par.lambda = 0.2, par.kappa = 0.02, par.nu = 0.25;
  constitutive::StepOptions opt;
  opt.max_iterations = 1;
  Vec6 s0 = Vec6::Zero();
  s0.head<3>().setConstant(p0);
  auto state = constitutive::mcc_state_from_stress(par, s0, ocr * p0, 1 + e0);
  int cut_steps = 0;
  bool yielded = false;
  for (std::size_t i = 1; i < rep.steps.size(); ++i) {
    const auto& s = rep.steps[i];
    const double dt = s.load_factor - rep.steps[i - 1].load_factor;
    EXPECT_NEAR(dt, s.load_step, 1e-14);
    cut_steps += s.cutbacks > 0 ? 1 : 0;
    Vec6 d_eps = Vec6::Zero();
    d_eps << rate * dt, -rate / 2 * dt, -rate / 2 * dt, 0, 0, 0;
    const auto r = constitutive::mcc_step(par, opt, state, d_eps);
    ASSERT_EQ(r.status, constitutive::StepStatus::Ok) << "step " << i << ": " << r.reason;
    state = r.state;
    yielded = yielded || r.plastic;
    EXPECT_LT((s.stress - state.stress).norm(), 1e-8 * state.stress.norm()) << "step " << i;
    EXPECT_NEAR(s.internal[0], constitutive::pc_of(state), 1e-8 * constitutive::pc_of(state))
        << "step " << i;
  }
  std::printf("rolled back: %zu steps, %d after cut-backs\n", rep.steps.size() - 1, cut_steps);
  EXPECT_TRUE(yielded);
  EXPECT_GE(cut_steps, 3) << "the test needs rejected steps";
}

// A geostatic layer (plane strain, width B, height H, smooth side walls, fixed base) under its
// own weight gamma and a surcharge q_s on the top is in equilibrium at t = 0: with no further
// load nothing moves, the stresses stay sigma_v = q_s + gamma depth, sigma_h = K0 sigma_v, and
// the base carries the weight plus the surcharge, (q_s + gamma H) B per unit length. The
// initial stress is linear in depth, so Gauss quadrature integrates it exactly: the balance
// holds to round-off (1e-9 relative; ||u|| against the displacement the surcharge alone
// would cause in an elastic layer of the initial stiffness, K = v p / kappa).
TEST(FemStepping, GeostaticLayerIsAtRest) {
  const double B = 2, H = 4, gamma = 2e4, qs = 5e4, k0 = 0.5;
  const auto rep =
      run_yaml(fmt::format("mesh: {{dim: 2, degree: 2, lx: {}, ly: {}, nx: 2, ny: 4}}\n"
                           "material: {{model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}}\n"
                           "initial_stress: {{kind: geostatic, unit_weight: {}, surcharge: {}, k0: "
                           "{}, ocr: 1.5, e0: 0.6}}\n"
                           "loading: {{load_factor_end: 1, load_step: 0.5, load_step_max: 0.5}}\n"
                           "solver: {{tolerance: 1.0e-12}}\n"
                           "output: {{monitor_face: y0}}\n"
                           "boundary:\n"
                           "  - {{face: x0, kind: displacement, component: x}}\n"
                           "  - {{face: x1, kind: displacement, component: x}}\n"
                           "  - {{face: y0, kind: displacement, component: x}}\n"
                           "  - {{face: y0, kind: displacement, component: y}}\n"
                           "  - {{face: y1, kind: pressure, value: {}}}\n",
                           B, H, gamma, qs, k0, qs));
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const double sv_mean = qs + gamma * H / 2; // volume average of sigma_v over the layer
  const double K = 1.6 * qs / 0.02;          // smallest initial bulk modulus v p / kappa
  const double u_scale = qs / K * H * std::sqrt(B * H);
  for (const auto& s : rep.steps) {
    EXPECT_NEAR(s.load, (qs + gamma * H) * B, 1e-9 * (qs + gamma * H) * B) << "t " << s.load_factor;
    EXPECT_NEAR(s.stress[1], sv_mean, 1e-9 * sv_mean) << "t " << s.load_factor;
    EXPECT_NEAR(s.stress[0], k0 * sv_mean, 1e-9 * sv_mean) << "t " << s.load_factor;
    EXPECT_LT(s.u_l2, 1e-9 * u_scale) << "t " << s.load_factor;
    EXPECT_EQ(s.yielded_fraction, 0.0) << "t " << s.load_factor;
  }
}

// Simple shear by tractions (issue 6 item 3: traction and mixed conditions): an elastic block
// on a fixed base with the shear traction tau on its top (along x) and the complementary
// shear tractions on its sides (along y, +tau on x1, -tau on x0: sigma n with sigma_xy = tau).
// The exact solution is uniform simple shear, u_x = (tau / G) y, u_y = 0 (pure shear stress
// gives no normal strain, so the fixed base constrains nothing): the top moves by tau H / G,
// and the load on the top is the applied tau B. Q1 reproduces the linear field: 1e-9.
TEST(FemStepping, ShearTractionGivesSimpleShear) {
  const double E = 1e8, nu = 0.3, tau = 1e4, B = 2, H = 1;
  const double G = E / (2 * (1 + nu));
  const auto rep =
      run_yaml(fmt::format("mesh: {{dim: 2, degree: 1, lx: {}, ly: {}, nx: 4, ny: 2}}\n"
                           "material: {{model: linear_elastic, E: {}, nu: {}}}\n"
                           "loading: {{load_factor_end: 1, load_step: 1, load_step_max: 1}}\n"
                           "solver: {{tolerance: 1.0e-12}}\n"
                           "output: {{monitor_face: y1, monitor_component: x}}\n"
                           "boundary:\n"
                           "  - {{face: y0, kind: displacement, component: x}}\n"
                           "  - {{face: y0, kind: displacement, component: y}}\n"
                           "  - {{face: y1, kind: traction, component: x, rate: {}}}\n"
                           "  - {{face: x1, kind: traction, component: y, rate: {}}}\n"
                           "  - {{face: x0, kind: traction, component: y, rate: {}}}\n",
                           B, H, E, nu, tau, tau, -tau));
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const auto& s = rep.steps.back();
  // monitor_component x: "into the body" is -x, so the top moving along +x is a negative
  // settlement, and the applied traction along +x a negative load.
  EXPECT_NEAR(-s.settlement, tau * H / G, 1e-9 * tau * H / G);
  EXPECT_NEAR(-s.load, tau * B, 1e-9 * tau * B);
  EXPECT_LT(s.stress_spread, 1e-9 * tau);
  EXPECT_NEAR(s.stress[5], -tau, 1e-9 * tau) << "compression positive: sigma_xy = -tau";
}
