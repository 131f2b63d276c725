// Hard cases of the MCC material point: one huge increment against the same in 1,000 steps,
// a start from p = 0, biaxial tension into the apex, heavily overconsolidated softening down to
// the pc floor, a load reversal inside one increment, yield-surface consistency.
#include "test_mcc_common.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cstdio>

using namespace clastic::constitutive;
using namespace clastic::constitutive::testing;

namespace {

class HardCases : public ::testing::TestWithParam<Variant> {};

/// n equal steps of d / n; the state after the last (ASSERTs every step Ok).
MaterialState march(const Variant& var, const MccParameters& par, const StepOptions& o,
                    MaterialState s, const Vec6& d, int n) {
  for (int i = 0; i < n; ++i) {
    const StepResult r = step_of(var, par, o, s, d / n);
    EXPECT_EQ(r.status, StepStatus::Ok) << r.reason << " at step " << i;
    if (r.status != StepStatus::Ok) return s;
    s = r.state;
  }
  return s;
}

double rel_diff(const Vec6& a, const Vec6& b) {
  return (a - b).norm() / b.norm();
}

const Elasticity kAll[] = {Elasticity::ConstantPoisson, Elasticity::ConstantShear,
                           Elasticity::Hyperelastic};

// 10 % shear strain (eps_q = 0.1, isochoric) in one increment from a normally consolidated
// state. Reference: 1,000 implicit steps (backward Euler converges at first order; at 1,000
// steps of 1e-4 it is within ~1e-4 of the exact path). Measured agreement (printed):
// explicit one step ~1e-6 of its own 1,000 steps and ~1e-4 of the implicit reference; the
// implicit single step is first order in a 10 % step: 6.6 % (hypoelastic) to 8 % (Houlsby).
TEST_P(HardCases, HugeIncrementMatchesThousandSteps) {
  const Variant& var = GetParam();
  for (Elasticity el : kAll) {
    if (!supports(var, el)) continue;
    const MccParameters par = with(var, sand(el));
    const MaterialState s0 = mcc_isotropic_state(par, 1e6, 1.0, 0.8);
    Vec6 d;
    d << 0.1, -0.05, -0.05, 0, 0, 0; // eps_q = 2/3 (0.1 + 0.05) = 0.1
    const MaterialState ref = march(var, par, tight(), s0, d, 1000);
    const StepResult imp = step_of(var, par, tight(), s0, d);
    ASSERT_EQ(imp.status, StepStatus::Ok) << name_of(el) << ": " << imp.reason;
    StepOptions eo = tight(Integrator::Explicit);
    const StepResult exp1 = step_of(var, par, eo, s0, d);
    ASSERT_EQ(exp1.status, StepStatus::Ok) << name_of(el) << ": " << exp1.reason;
    const MaterialState exp_ref = march(var, par, eo, s0, d, 1000);
    const double e_imp = rel_diff(imp.state.stress, ref.stress);
    const double e_exp = rel_diff(exp1.state.stress, exp_ref.stress);
    const double e_cross = rel_diff(exp_ref.stress, ref.stress);
    std::printf("  %-16s 1 step vs 1000: implicit %.2e, explicit %.2e (%d substeps); "
                "explicit-1000 vs implicit-1000 %.2e\n",
                name_of(el), e_imp, e_exp, exp1.substeps, e_cross);
    // First-order backward Euler over one 10 % step; the non-associated variant's path bends
    // more (measured 10.4 %).
    EXPECT_LT(e_imp, var.m_yield_factor > 0 ? 0.11 : 0.1);
    // Error-controlled: the single call substeps itself (13,670 to 16,484 substeps); measured
    // 7.5e-12 to 2.1e-9 over the variants and elasticities, so 1e-8 (a first-order or an
    // uncontrolled explicit step is off by 1e-2).
    EXPECT_LT(e_exp, 1e-8);
    EXPECT_LT(e_cross, 1e-3); // two integrators, same model, fine steps
    EXPECT_LT(std::abs(f_rel(par, imp.state)), 1e-10);
    EXPECT_LT(std::abs(f_rel(par, exp1.state)), 1e-8);
  }
}

// A start at p = 0 (the default MaterialState: no stress, pc = 0): the elastic law starts
// from p_floor and pc from pc_floor (docs/constitutive.md); isotropic compression then runs
// along the NCL. Its slope -dv / d ln p is lambda exactly for the hypoelastic forms (secant v,
// mcc_kernel.cpp) and v_bar kappa* + (lambda - kappa) for Houlsby (elastic part straight in
// ln v - ln p): exact to round-off for the implicit return, to STOL for the explicit one. For
// Houlsby the explicit ODE has the slope v kappa* + (lambda - kappa) at the current v, whose
// average over a step differs from the secant v_bar at O(dv^2 kappa*): measured 4.5e-5, so 1e-4.
TEST_P(HardCases, StartFromZeroPressure) {
  const Variant& var = GetParam();
  for (Elasticity el : kAll) {
    if (!supports(var, el)) continue;
    const MccParameters par = with(var, sand(el));
    for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
      MaterialState s = el == Elasticity::Hyperelastic ? mcc_isotropic_state(par, 0.0, 1.0, 0.8)
                                                       : MaterialState{};
      if (el != Elasticity::Hyperelastic) s.v = 1.8;
      Vec6 d;
      d << 0.02, 0.02, 0.02, 0, 0, 0;
      StepResult r = step_of(var, par, tight(integ), s, d);
      ASSERT_EQ(r.status, StepStatus::Ok) << name_of(el) << ": " << r.reason;
      EXPECT_TRUE(r.state.stress.allFinite());
      EXPECT_TRUE(r.tangent.allFinite());
      EXPECT_TRUE(r.plastic);
      bool stiff_cut = false;
      const bool log_e = par.compression == Compression::LnELnP;
      for (int i = 0; i < 20 && !stiff_cut; ++i) {
        // ln e - ln p cannot close the voids (p -> inf as e -> 0): stop at e ~ 0.1.
        if (log_e && r.state.v * std::exp(-0.06) < 1.1) break;
        const StepResult n = step_of(var, par, tight(integ), r.state, d);
        // Constant G at p ~ 1 Pa means G / K = kappa G / (v p) ~ 1e5: the deviatoric relaxation
        // rate 6 G dlambda makes forward Euler stiff, and the explicit integrator asks for a cut
        // (a defined status with its reason) instead of running unbounded substeps.
        stiff_cut = el == Elasticity::ConstantShear && integ == Integrator::Explicit &&
                    n.status == StepStatus::Cut &&
                    std::string(n.reason) == "explicit: too many substeps";
        if (stiff_cut) break;
        ASSERT_EQ(n.status, StepStatus::Ok) << name_of(el) << " step " << i << ": " << n.reason;
        const double v1 = r.state.v, v2 = n.state.v;
        const double dlnp = std::log(mean_stress(n.state.stress) / mean_stress(r.state.stress));
        // v - ln p: -dv / d ln p; ln e - ln p: -d ln e / d ln p.
        const double slope = log_e ? -std::log((v2 - 1) / (v1 - 1)) / dlnp : -(v2 - v1) / dlnp;
        const double v_bar = (v1 - v2) / 0.06;
        const double expected = log_e ? par.lambda_e
                                : el == Elasticity::Hyperelastic
                                    ? v_bar * par.kappa_star + (par.lambda - par.kappa)
                                    : par.lambda;
        const double tol = integ == Integrator::Implicit    ? 1e-9
                           : el == Elasticity::Hyperelastic ? 1e-4
                                                            : 1e-5;
        EXPECT_NEAR(slope, expected, tol * expected) << name_of(el) << " step " << i;
        r = n;
      }
      if (stiff_cut) continue;
      EXPECT_GT(mean_stress(r.state.stress), 500.0) << name_of(el); // from ~1 Pa, v 1.8 -> ~0.5
    }
  }
}

// Biaxial tension: stretching in two directions drives p towards zero. p never goes below
// p_floor and never NaN: the step ends at the apex (p_floor I, no deviator) with a finite,
// positive definite (elastic) tangent and the reason saying so.
TEST_P(HardCases, BiaxialTensionEndsAtTheApex) {
  const Variant& var = GetParam();
  for (Elasticity el : kAll) {
    if (!supports(var, el)) continue;
    const MccParameters par = with(var, sand(el));
    for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
      MaterialState s = mcc_isotropic_state(par, 1e5, 2.0, 0.8);
      Vec6 d;
      d << -0.02, -0.02, 0, 0, 0, 0;
      bool apex = false;
      for (int i = 0; i < 40; ++i) {
        const StepResult r = step_of(var, par, tight(integ), s, d);
        ASSERT_EQ(r.status, StepStatus::Ok) << name_of(el) << ": " << r.reason;
        ASSERT_TRUE(r.state.stress.allFinite());
        ASSERT_TRUE(r.tangent.allFinite());
        EXPECT_GE(mean_stress(r.state.stress), par.p_floor * (1 - 1e-12));
        EXPECT_LE(f_rel(par, r.state), 1e-6);
        if (std::string(r.reason).rfind("apex", 0) == 0) {
          apex = true;
          EXPECT_NEAR(mean_stress(r.state.stress), par.p_floor, 1e-12);
          EXPECT_LT(deviator_q(r.state.stress), 1e-12);
          const Eigen::SelfAdjointEigenSolver<Mat6> eig(0.5 * (r.tangent + r.tangent.transpose()));
          EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
        }
        s = r.state;
      }
      EXPECT_TRUE(apex) << name_of(el);
    }
  }
}

// Heavily overconsolidated (OCR 10 and 50) material sheared with imposed dilation: yield on the
// dry side, softening of pc all the way to pc_floor. Along the path: pc never increases, the
// dissipation sigma . d eps^p = dgamma M^2 p pc is never negative (no negative multiplier), and q
// after its peak decreases monotonically (no oscillation). Hypoelastic forms only: the Houlsby
// law cannot reach this dry side (next test).
TEST_P(HardCases, OverconsolidatedSofteningToTheFloor) {
  const Variant& var = GetParam();
  for (Elasticity el : {Elasticity::ConstantPoisson, Elasticity::ConstantShear}) {
    const MccParameters par = with(var, sand(el));
    for (double ocr : {10.0, 50.0}) {
      for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
        MaterialState s = mcc_isotropic_state(par, 1e5, ocr, 0.8);
        Vec6 d;
        d << -1e-3, -1e-3, -1e-3, 0, 0, 4e-3;
        double q_peak = 0, q_prev = 0, pc_prev = pc_of(s);
        bool plastic = false, past_peak = false, floored = false, apex = false;
        int n_up_after_peak = 0;
        for (int i = 0; i < 3000 && !floored; ++i) {
          const StepResult r = step_of(var, par, tight(integ), s, d);
          apex = std::string(r.reason).rfind("apex", 0) == 0;
          ASSERT_EQ(r.status, StepStatus::Ok) << name_of(el) << " OCR " << ocr << ": " << r.reason;
          ASSERT_TRUE(r.state.stress.allFinite());
          const Vec6 dep = r.state.eps_p - s.eps_p;
          const Vec6 mid = 0.5 * (r.state.stress + s.stress);
          if (r.plastic && std::string(r.reason).empty()) {
            plastic = true;
            EXPECT_GE(r.state.stress.dot(dep), -1e-12 * mid.norm() * dep.norm());
          }
          EXPECT_LE(pc_of(r.state), pc_prev * (1 + 1e-12));
          const double q = deviator_q(r.state.stress);
          if (plastic && q < q_prev) past_peak = true;
          if (past_peak && q > q_prev * (1 + 1e-9)) ++n_up_after_peak;
          q_peak = std::max(q_peak, q);
          q_prev = q;
          pc_prev = pc_of(r.state);
          s = r.state;
          floored = pc_of(s) <= par.pc_floor * (1 + 1e-12);
        }
        EXPECT_TRUE(plastic);
        // ln e - ln p with constant nu: the swelling modulus K = p v / (e kappa_e) tends to
        // p / kappa_e as the imposed dilation makes e large (v p / kappa grows without bound),
        // and the state settles at the apex p_floor (every later step ends there) while pc is
        // still about twice its floor (measured 4.2 Pa against 2): a defined end state of the
        // tension policy. MCC passes through the apex too and softens on to the floor.
        const bool apex_first =
            var.compression == Compression::LnELnP && apex && pc_of(s) < 3 * par.pc_floor;
        EXPECT_TRUE(floored || apex_first) << name_of(el) << " OCR " << ocr << " pc " << pc_of(s);
        EXPECT_EQ(n_up_after_peak, 0) << name_of(el) << " OCR " << ocr;
      }
    }
  }
}

// The Houlsby (1985) law bounds the elastic stress ratio: with p = p_bar (1 + 1.5 g eps_q^2 /
// kappa*) and q = 3 g p_bar eps_q, eta = q / p peaks at sqrt(1.5 g kappa*) (0.82 for these
// parameters), below the eta = M sqrt(pc / p - 1) >= M of the dry side at OCR >= 2. So OCR 10 and
// 50 states sheared with dilation never yield: they unload elastically to the apex, with eta
// below the bound all the way, and no NaN.
TEST_P(HardCases, HyperelasticStressRatioIsBounded) {
  const Variant& var = GetParam();
  if (!supports(var, Elasticity::Hyperelastic)) GTEST_SKIP() << "no Houlsby form of ln e - ln p";
  const MccParameters par = with(var, sand(Elasticity::Hyperelastic));
  const double eta_max = std::sqrt(1.5 * par.g_ratio * par.kappa_star);
  for (double ocr : {10.0, 50.0}) {
    for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
      MaterialState s = mcc_isotropic_state(par, 1e5, ocr, 0.8);
      Vec6 d;
      d << -1e-3, -1e-3, -1e-3, 0, 0, 4e-3;
      bool apex = false;
      for (int i = 0; i < 1000 && !apex; ++i) {
        const StepResult r = step_of(var, par, tight(integ), s, d);
        ASSERT_EQ(r.status, StepStatus::Ok) << r.reason;
        ASSERT_TRUE(r.state.stress.allFinite());
        apex = std::string(r.reason).rfind("apex", 0) == 0;
        EXPECT_TRUE(!r.plastic || apex) << "step " << i;
        EXPECT_LE(deviator_q(r.state.stress), eta_max * mean_stress(r.state.stress) * (1 + 1e-12));
        s = r.state;
      }
      EXPECT_TRUE(apex);
    }
  }
}

// Load reversal inside one increment: from a state yielding in triaxial compression, one
// increment of axial extension unloads through the elastic region and yields again in
// extension. Compared with the same increment in 1,000 steps.
TEST_P(HardCases, LoadReversalInsideOneIncrement) {
  const Variant& var = GetParam();
  for (Elasticity el : kAll) {
    if (!supports(var, el)) continue;
    const MccParameters par = with(var, sand(el));
    MaterialState s0 = mcc_isotropic_state(par, 1e6, 1.0, 0.8);
    Vec6 dc;
    dc << 0.01, -0.005, -0.005, 0, 0, 0;
    s0 = march(var, par, tight(), s0, dc, 100); // yielding in compression, q > 0
    Vec6 d;
    d << -0.06, 0.03, 0.03, 0, 0, 0; // reverse: through q = 0 into extension
    const MaterialState ref = march(var, par, tight(), s0, d, 1000);
    // The reference path: elastic then plastic in extension (s_xx < mean).
    ASSERT_LT(ref.stress[0], mean_stress(ref.stress));
    const StepResult imp = step_of(var, par, tight(), s0, d);
    const StepResult exp1 = step_of(var, par, tight(Integrator::Explicit), s0, d);
    ASSERT_EQ(imp.status, StepStatus::Ok) << imp.reason;
    ASSERT_EQ(exp1.status, StepStatus::Ok) << exp1.reason;
    EXPECT_TRUE(imp.plastic);
    EXPECT_TRUE(exp1.plastic);
    const double e_imp = rel_diff(imp.state.stress, ref.stress);
    const double e_exp = rel_diff(exp1.state.stress, ref.stress);
    std::printf("  %-16s reversal, 1 step vs 1000 implicit: implicit %.2e, explicit %.2e\n",
                name_of(el), e_imp, e_exp);
    // First order over a 6 % reversal: measured 2 to 7.5 % (MCC), 10.3 % (non-associated).
    EXPECT_LT(e_imp, var.m_yield_factor > 0 ? 0.11 : 0.1);
    EXPECT_LT(e_exp, 3e-4); // Pegasus re-entry plus STOL 1e-8 substeps: measured 5e-5 to 1.1e-4
  }
}

// Every plastic step ends on the surface: |f| / (M pc)^2 within the integrator's tolerance.
TEST_P(HardCases, PlasticStepsEndOnTheSurface) {
  const Variant& var = GetParam();
  for (Elasticity el : kAll) {
    if (!supports(var, el)) continue;
    const MccParameters par = with(var, sand(el));
    for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
      StepOptions o = tight(integ);
      MaterialState s = yielded_3d_state(par, 1.0, var);
      Vec6 d;
      d << 1.5e-3, -0.2e-3, 0.4e-3, 0.7e-3, -0.9e-3, 0.3e-3;
      int n_plastic = 0;
      for (int i = 0; i < 50; ++i) {
        const StepResult r = step_of(var, par, o, s, d);
        ASSERT_EQ(r.status, StepStatus::Ok) << r.reason;
        if (r.plastic) {
          ++n_plastic;
          const double tol = integ == Integrator::Implicit ? o.tolerance : o.drift_tolerance;
          EXPECT_LE(std::abs(f_rel(par, r.state)), tol * 1.0001);
        }
        s = r.state;
      }
      EXPECT_EQ(n_plastic, 50);
    }
  }
}

} // namespace

namespace {

// The Cut contract: with too few local iterations allowed the implicit step does not pretend,
// it returns Cut with a factor in (0, 1), the reason, and the start state untouched; a caller
// that sub-steps by that factor (what the driver and the FE solver do) completes the increment.
TEST_P(HardCases, NewtonFailureReturnsCutAndSubsteppingRecovers) {
  const Variant& var = GetParam();
  const MccParameters par = with(var, sand(Elasticity::ConstantPoisson));
  const MaterialState s0 = mcc_isotropic_state(par, 1e6, 1.0, 0.8);
  Vec6 d;
  d << 0.1, -0.05, -0.05, 0, 0, 0;
  StepOptions o = tight();
  o.max_iterations = 1;
  const StepResult r = step_of(var, par, o, s0, d);
  ASSERT_EQ(r.status, StepStatus::Cut);
  EXPECT_GT(r.cut_factor, 0.0);
  EXPECT_LT(r.cut_factor, 1.0);
  EXPECT_STREQ(r.reason, "implicit: local Newton did not converge");
  EXPECT_EQ(r.state.stress, s0.stress);
  // Sub-step by the suggested factor, growing again after a success (3 iterations allowed).
  o.max_iterations = 3;
  MaterialState s = s0;
  double done = 0, frac = 1;
  int n_pieces = 0;
  while (done < 1 - 1e-12 && n_pieces < 10000) {
    frac = std::min(frac, 1 - done);
    const StepResult p = step_of(var, par, o, s, frac * d);
    if (p.status == StepStatus::Cut) {
      frac *= p.cut_factor;
      continue;
    }
    ASSERT_EQ(p.status, StepStatus::Ok) << p.reason;
    s = p.state;
    done += frac;
    frac *= 2;
    ++n_pieces;
  }
  EXPECT_NEAR(done, 1.0, 1e-12);
  const MaterialState ref = march(var, par, tight(), s0, d, n_pieces);
  EXPECT_LT(rel_diff(s.stress, ref.stress), 0.1); // same model, comparable step sizes
}

} // namespace

// The ellipse centre p = pc / 2, q = 0 (isotropic OCR 2, the seed paper's state after unloading
// from 40 to 20 MPa): the distance-form yield residual has a square root of zero there. A zero
// increment must return the start state unchanged, and small increments in any direction
// must be elastic steps with the elastic tangent (found by the FE solver's t = 0 check).
TEST_P(HardCases, EllipseCentreIsAnOrdinaryElasticState) {
  const Variant& var = GetParam();
  for (const auto el : kAll) {
    if (!supports(var, el)) continue;
    for (const auto integ : {Integrator::Implicit, Integrator::Explicit}) {
      const MccParameters par = with(var, sand(el));
      const MaterialState s0 = mcc_isotropic_state(par, 20e6, 2.0, 0.5);
      ASSERT_DOUBLE_EQ(mean_stress(s0.stress), 0.5 * pc_of(s0));
      const StepResult r0 = step_of(var, par, tight(integ), s0, Vec6::Zero());
      ASSERT_EQ(r0.status, StepStatus::Ok) << name_of(el) << ": " << r0.reason;
      EXPECT_FALSE(r0.plastic);
      EXPECT_LE((r0.state.stress - s0.stress).norm(), 1e-12 * s0.stress.norm());
      EXPECT_TRUE(r0.tangent.allFinite());
      const Mat6 De = mcc_elastic_tangent(par, s0);
      EXPECT_LE((r0.tangent - De).norm(), 1e-8 * De.norm()) << name_of(el);
      Vec6 d;
      d << 1e-6, -2e-6, 0.5e-6, 1e-6, 0.0, -1e-6;
      const StepResult r1 = step_of(var, par, tight(integ), s0, d);
      ASSERT_EQ(r1.status, StepStatus::Ok) << name_of(el) << ": " << r1.reason;
      EXPECT_FALSE(r1.plastic);
      EXPECT_TRUE(r1.state.stress.allFinite());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, HardCases, ::testing::ValuesIn(variants()), variant_name);
