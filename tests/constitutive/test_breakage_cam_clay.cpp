// Breakage Cam Clay against references that share no code with its integrator: the declared
// laws on the isotropic normal compression line (evaluated here from their formulas), MCC
// itself where the model must reduce to it, the closed-form undrained path of MCC (breakage an
// output there), the monotonicity of B, and scaling of every stress-like input.
#include "test_mcc_common.hpp"

#include "clastic/constitutive/breakage.hpp"
#include "clastic/constitutive/closed_form.hpp"
#include "clastic/constitutive/element_test.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::constitutive;
using namespace clastic::constitutive::testing;

namespace {

BreakageCamClayParameters crushing_sand(Compression c = Compression::VLnP) {
  BreakageCamClayParameters p;
  p.cam_clay = sand(Elasticity::ConstantPoisson);
  p.cam_clay.compression = c;
  p.cam_clay.lambda_e = 0.15;
  p.cam_clay.kappa_e = 0.03;
  p.breakage = {true, 0.02, 1.8e8, 0.7};
  return p;
}

/// The Weibull law of breakage.hpp, written out independently of breakage_at.
double weibull(const BreakageLaw& b, double pc) {
  return b.B0 + (1 - b.B0) * (1 - std::exp(-std::pow(pc / b.p_B, b.n_B)));
}

StepFunction function_of(const BreakageCamClayParameters& p, const StepOptions& o) {
  return
      [p, o](const MaterialState& s, const Vec6& d) { return breakage_cam_clay_step(p, o, s, d); };
}

// Isotropic normal compression from 1 to 40 MPa in 200 strain-controlled steps: B(p) is the
// Weibull law exactly (pc = p on the NCL), and the declared compression line is straight:
// -dv / d ln p = lambda (v_ln_p), -d ln e / d ln p = lambda_e (ln_e_ln_p), to the local Newton
// tolerance, for both integrators (the explicit one to its error tolerance STOL).
TEST(BreakageCamClay, NormalCompressionLineCarriesTheDeclaredLaws) {
  for (Compression c : {Compression::VLnP, Compression::LnELnP}) {
    for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
      const BreakageCamClayParameters par = crushing_sand(c);
      MaterialState s = breakage_cam_clay_isotropic_state(par, 1e6, 1e6, 0.8);
      EXPECT_DOUBLE_EQ(breakage_of(s), weibull(par.breakage, 1e6));
      Vec6 d;
      d << 2e-3, 2e-3, 2e-3, 0, 0, 0;
      const double tol = integ == Integrator::Implicit ? 1e-9 : 1e-5;
      for (int i = 0; i < 60; ++i) {
        const StepResult r = breakage_cam_clay_step(par, tight(integ), s, d);
        ASSERT_EQ(r.status, StepStatus::Ok) << r.reason;
        ASSERT_TRUE(r.plastic);
        const double p0 = mean_stress(s.stress), p1 = mean_stress(r.state.stress);
        EXPECT_NEAR(pc_of(r.state), p1, 1e-9 * p1); // on the NCL
        EXPECT_NEAR(breakage_of(r.state), weibull(par.breakage, p1), 1e-9);
        const double dlnp = std::log(p1 / p0);
        const double slope = c == Compression::VLnP ? -(r.state.v - s.v) / dlnp
                                                    : -std::log((r.state.v - 1) / (s.v - 1)) / dlnp;
        const double expected =
            c == Compression::VLnP ? par.cam_clay.lambda : par.cam_clay.lambda_e;
        EXPECT_NEAR(slope, expected, tol * expected) << "step " << i;
        s = r.state;
      }
      EXPECT_GT(mean_stress(s.stress), 5e6);
    }
  }
}

// The swelling line of the chosen law: unloading from 40 to 20 MPa is elastic, straight with
// slope kappa (v - ln p) or kappa_e (ln e - ln p), and leaves B and pc as they were.
TEST(BreakageCamClay, UnloadingFollowsTheSwellingLineAndKeepsB) {
  for (Compression c : {Compression::VLnP, Compression::LnELnP}) {
    const BreakageCamClayParameters par = crushing_sand(c);
    const MaterialState s0 = breakage_cam_clay_isotropic_state(par, 40e6, 40e6, 0.3);
    MaterialState s = s0;
    Vec6 d;
    d << -2e-4, -2e-4, -2e-4, 0, 0, 0;
    while (mean_stress(s.stress) > 20e6) {
      const StepResult r = breakage_cam_clay_step(par, tight(), s, d);
      ASSERT_EQ(r.status, StepStatus::Ok);
      EXPECT_FALSE(r.plastic);
      EXPECT_EQ(breakage_of(r.state), breakage_of(s0));
      EXPECT_EQ(pc_of(r.state), pc_of(s0));
      s = r.state;
    }
    const double dlnp = std::log(mean_stress(s.stress) / mean_stress(s0.stress));
    const double slope =
        c == Compression::VLnP ? -(s.v - s0.v) / dlnp : -std::log((s.v - 1) / (s0.v - 1)) / dlnp;
    const double expected = c == Compression::VLnP ? par.cam_clay.kappa : par.cam_clay.kappa_e;
    EXPECT_NEAR(slope, expected, 1e-10 * expected);
  }
}

// M_yield equal to M and the breakage law off: the same stresses, strains, pc and v as mcc_step,
// bit for bit, along a drained triaxial path through yield to the critical state (implicit and
// explicit), and B stays B0.
TEST(BreakageCamClay, ReducesToMccBitwise) {
  for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
    BreakageCamClayParameters par = crushing_sand();
    par.cam_clay.M_yield = par.cam_clay.M;
    par.breakage.on = false;
    MaterialState a = mcc_isotropic_state(par.cam_clay, 1e6, 1.5, 0.8);
    MaterialState b = a;
    breakage_of(b) = par.breakage.B0;
    Vec6 d;
    d << 1e-3, -0.3e-3, -0.3e-3, 0.2e-3, 0, 0;
    int n_plastic = 0;
    for (int i = 0; i < 150; ++i) {
      const StepResult ra = mcc_step(par.cam_clay, tight(integ), a, d);
      const StepResult rb = breakage_cam_clay_step(par, tight(integ), b, d);
      ASSERT_EQ(ra.status, StepStatus::Ok);
      ASSERT_EQ(rb.status, StepStatus::Ok);
      n_plastic += ra.plastic;
      ASSERT_EQ(ra.state.stress, rb.state.stress) << "step " << i;
      ASSERT_EQ(ra.tangent, rb.tangent) << "step " << i;
      ASSERT_EQ(ra.state.eps_p, rb.state.eps_p);
      ASSERT_EQ(pc_of(ra.state), pc_of(rb.state));
      ASSERT_EQ(ra.state.v, rb.state.v);
      ASSERT_EQ(breakage_of(rb.state), par.breakage.B0);
      a = ra.state;
      b = rb.state;
    }
    EXPECT_GT(n_plastic, 100);
  }
}

// Breakage on, associated flow: the undrained triaxial path of the element-test driver follows
// the closed form of MCC (Wood 1990; closed_form.hpp), and B is the Weibull law of the pc that
// path reaches.
TEST(BreakageCamClay, UndrainedPathFollowsTheMccClosedForm) {
  const BreakageCamClayParameters par = crushing_sand();
  const MaterialState s0 = breakage_cam_clay_isotropic_state(par, 10e6, 10e6, 0.6);
  const std::vector<Stage> stages = {undrained_triaxial_stage(Target::EpsA, 0.08, 400)};
  const ElementTestResult r =
      run_element_test(function_of(par, tight()), s0, stages, DriverOptions{});
  ASSERT_TRUE(r.completed());
  const closed_form::UndrainedTriaxial path(par.cam_clay, 10e6, 10e6, 1.6);
  double worst = 0, worst_b = 0;
  for (const ElementStep& st : r.steps) {
    if (st.stage < 0) continue; // row 0: the isotropic start
    const double p = mean_stress(st.sigma), q = deviator_q(st.sigma);
    const double q_ref = path.q_at_p(p);
    worst = std::max(worst, std::abs(q - q_ref) / 10e6);
    worst_b = std::max(worst_b, std::abs(st.internal[kBreakageSlot] -
                                         weibull(par.breakage, st.internal[kPcSlot])));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_b, 1e-12);
}

// Load, unload and reload (isotropic, then a triaxial excursion past yield and back): B never
// decreases along the path, and it grows only on plastic steps that raise pc.
TEST(BreakageCamClay, BreakageNeverDecreases) {
  for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
    BreakageCamClayParameters par = crushing_sand();
    par.cam_clay.M_yield = 0.8 * par.cam_clay.M;
    MaterialState s = breakage_cam_clay_isotropic_state(par, 2e6, 4e6, 0.7);
    Vec6 load, shear;
    load << 2e-3, 2e-3, 2e-3, 0, 0, 0;
    shear << 2e-3, -1e-3, -1e-3, 0, 0, 0;
    const std::vector<Vec6> path = {load, -load, load, shear, -shear, -load, shear, load};
    int n_grew = 0;
    for (const Vec6& d : path) {
      for (int i = 0; i < 40; ++i) {
        const StepResult r = breakage_cam_clay_step(par, tight(integ), s, d);
        ASSERT_EQ(r.status, StepStatus::Ok) << r.reason;
        EXPECT_GE(breakage_of(r.state), breakage_of(s));
        if (breakage_of(r.state) > breakage_of(s)) {
          ++n_grew;
          EXPECT_TRUE(r.plastic);
          EXPECT_GT(pc_of(r.state), pc_of(s));
        }
        s = r.state;
      }
    }
    EXPECT_GT(n_grew, 20);
  }
}

// Scaling every stress-like input (p_B, the moduli, the floors, the state) by c scales the
// stresses and pc by c and leaves B and v unchanged, to round-off.
TEST(BreakageCamClay, UnitInvariance) {
  for (Compression comp : {Compression::VLnP, Compression::LnELnP}) {
    BreakageCamClayParameters a = crushing_sand(comp);
    a.cam_clay.M_yield = 0.85 * a.cam_clay.M;
    BreakageCamClayParameters b = a;
    const double c = 1e-6; // Pa -> MPa
    b.cam_clay.G *= c;
    b.cam_clay.p_floor *= c;
    b.cam_clay.pc_floor *= c;
    b.cam_clay.p_ref *= c;
    b.breakage.p_B *= c;
    MaterialState sa = breakage_cam_clay_isotropic_state(a, 2e6, 3e6, 0.7);
    MaterialState sb = breakage_cam_clay_isotropic_state(b, 2e6 * c, 3e6 * c, 0.7);
    Vec6 d;
    d << 3e-3, -0.5e-3, -1e-3, 0.4e-3, 0, 0.2e-3;
    for (int i = 0; i < 50; ++i) {
      const StepResult ra = breakage_cam_clay_step(a, tight(), sa, d);
      const StepResult rb = breakage_cam_clay_step(b, tight(), sb, d);
      ASSERT_EQ(ra.status, StepStatus::Ok);
      ASSERT_EQ(rb.status, StepStatus::Ok);
      sa = ra.state;
      sb = rb.state;
    }
    EXPECT_LT((sb.stress / c - sa.stress).norm(), 1e-10 * sa.stress.norm());
    EXPECT_NEAR(pc_of(sb) / c, pc_of(sa), 1e-10 * pc_of(sa));
    EXPECT_NEAR(breakage_of(sb), breakage_of(sa), 1e-12);
    EXPECT_NEAR(sb.v, sa.v, 1e-13);
    EXPECT_GT(breakage_of(sa), 0.05);
  }
}

// Non-associated flow: the plastic strain follows the potential at M through the stress, so
// the plastic dilatancy of every plastic step is Cam Clay's with M, not with M_yield:
//   d eps_v^p / d eps_q^p = (M^2 - eta^2) / (2 eta),
// zero at the critical state q / p = M, compaction between M_yield and M (where the yield
// ellipse's own normal would dilate). Undrained (isochoric) strain steps from a normally
// consolidated state run up to the critical state. The implicit return evaluates the flow at
// the step's end (backward Euler): exact to round-off. The explicit one integrates it along its
// substeps: its mean dilatancy lies between the values at the step's start and end.
TEST(BreakageCamClay, NonAssociatedFlowFollowsThePotentialAtM) {
  for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
    BreakageCamClayParameters par = crushing_sand();
    par.cam_clay.M_yield = 0.75 * par.cam_clay.M;
    const double M = par.cam_clay.M;
    const auto dilatancy = [M](const MaterialState& st) {
      const double eta = deviator_q(st.stress) / mean_stress(st.stress);
      return (M * M - eta * eta) / (2 * eta);
    };
    MaterialState s = breakage_cam_clay_isotropic_state(par, 5e6, 5e6, 0.6);
    Vec6 d;
    d << 2e-4, -1e-4, -1e-4, 0, 0, 0;
    int n_checked = 0, n_between = 0;
    const char* name = integ == Integrator::Implicit ? "implicit" : "explicit";
    for (int i = 0; i < 1500; ++i) { // to eps_a = 30 %
      const StepResult r = breakage_cam_clay_step(par, tight(integ), s, d);
      ASSERT_EQ(r.status, StepStatus::Ok) << r.reason;
      if (r.plastic && i > 0) {
        const Vec6 dep = r.state.eps_p - s.eps_p;
        const double ratio = volumetric_strain(dep) / shear_strain(dep);
        const double end = dilatancy(r.state), start = dilatancy(s);
        if (integ == Integrator::Implicit) {
          EXPECT_NEAR(ratio, end, 1e-8 * (std::abs(end) + 0.01)) << name << " step " << i;
        } else {
          const double slack = 1e-6 * (std::abs(end) + 0.01);
          EXPECT_GE(ratio, std::min(start, end) - slack) << name << " step " << i;
          EXPECT_LE(ratio, std::max(start, end) + slack) << name << " step " << i;
        }
        ++n_checked;
        const double eta = deviator_q(r.state.stress) / mean_stress(r.state.stress);
        if (eta > yield_ratio(par.cam_clay) && eta < M) {
          ++n_between;
          EXPECT_GT(volumetric_strain(dep), 0.0) << name << ": compaction below M";
        }
      }
      s = r.state;
    }
    EXPECT_GT(n_checked, 1400) << name;
    EXPECT_GT(n_between, 10) << name;
    EXPECT_NEAR(deviator_q(s.stress) / mean_stress(s.stress), M, 1e-3 * M) << name;
  }
}

// The elastic moduli of the ln e - ln p law at an isotropic state: d ln e = -kappa_e d ln p
// gives K = p (v / e) / kappa_e (instead of v p / kappa), G = 3 K (1 - 2 nu) / (2 (1 + nu)).
TEST(BreakageCamClay, LnELawElasticModuli) {
  const BreakageCamClayParameters par = crushing_sand(Compression::LnELnP);
  const MaterialState s = breakage_cam_clay_isotropic_state(par, 2e6, 4e6, 0.4);
  const double p = 2e6, v = 1.4, e = 0.4;
  const double K = p * (v / e) / par.cam_clay.kappa_e;
  const double G = 3 * K * (1 - 2 * par.cam_clay.nu) / (2 * (1 + par.cam_clay.nu));
  const Mat6 D = mcc_elastic_tangent(par.cam_clay, s);
  EXPECT_NEAR(D(0, 1), K - 2.0 / 3.0 * G, 1e-12 * K);
  EXPECT_NEAR(D(0, 0), K + 4.0 / 3.0 * G, 1e-12 * K);
  EXPECT_NEAR(D(3, 3), G, 1e-12 * K);
}

} // namespace
