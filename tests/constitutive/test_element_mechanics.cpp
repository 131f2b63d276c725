// The driver's own mechanics, with simple step functions instead of MCC: linear isotropic
// elasticity (closed forms of Hooke's law: K0 = nu / (1 - nu), triaxial moduli), cut-backs on
// StepStatus::Cut and Failed, and a stage that cannot go on.
#include "clastic/constitutive/element_test.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::constitutive;

namespace {

constexpr double E = 2e8, nu = 0.3;

Mat6 hooke() {
  const double lam = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  Mat6 D = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      D(i, j) = lam;
    D(i, i) += 2 * mu;
    D(i + 3, i + 3) = mu; // engineering shear strain
  }
  return D;
}

// Linear elasticity; increments with a strain component above `limit` are refused with `status`.
StepFunction elastic(double limit = 1.0, StepStatus status = StepStatus::Cut) {
  return [limit, status](const MaterialState& s, const Vec6& d) {
    StepResult r;
    if (d.cwiseAbs().maxCoeff() > limit) {
      r.status = status;
      r.cut_factor = 0.5;
      r.reason = "increment too large for this test material";
      return r;
    }
    r.tangent = hooke();
    r.state = s;
    r.state.stress = s.stress + r.tangent * d;
    r.state.v = s.v * std::exp(-(d[0] + d[1] + d[2]));
    return r;
  };
}

MaterialState start(double p = 1e6) {
  MaterialState s;
  s.stress << p, p, p, 0, 0, 0;
  s.v = 1.8;
  s.internal[0] = 2 * p; // carried as an internal variable
  return s;
}

} // namespace

TEST(ElementMechanics, OedometricLinearElasticityHasK0OfHooke) {
  // e_y = e_z = 0: d s_r / d s_a = nu / (1 - nu), d s_a / d e_a = constrained modulus.
  const auto r =
      run_element_test(elastic(), start(), {oedometric_stage(Target::EpsA, 1e-3, 7)}, {});
  ASSERT_TRUE(r.completed());
  const ElementStep& a = r.steps.front();
  const ElementStep& b = r.steps.back();
  const double ds_a = b.sigma[0] - a.sigma[0], ds_r = b.sigma[1] - a.sigma[1];
  EXPECT_NEAR(ds_r / ds_a, nu / (1 - nu), 1e-12);
  EXPECT_NEAR(ds_a / 1e-3, E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)), 1e-6 * E);
  EXPECT_NEAR(b.eps[0], 1e-3, 1e-18); // the target is met (to round-off)
  EXPECT_EQ(r.steps.size(), 8u);
}

TEST(ElementMechanics, DrainedTriaxialStressControlGivesYoungsModulusAndPoisson) {
  // Lateral stresses held, q driven: e_a = dq / E, e_r = -nu dq / E, in one increment (the
  // conditions are linear in the strain for a linear material: Newton converges at once).
  const double dq = 3e5;
  const auto r =
      run_element_test(elastic(), start(), {drained_triaxial_stage(Target::Q, dq, 1)}, {});
  ASSERT_TRUE(r.completed());
  const ElementStep& b = r.steps.back();
  EXPECT_NEAR(b.eps[0], dq / E, 1e-15);
  EXPECT_NEAR(b.eps[1], -nu * dq / E, 1e-15);
  EXPECT_NEAR(b.sigma[1], 1e6, 1e-6);
  EXPECT_LE(b.iterations, 2);
}

TEST(ElementMechanics, EtaTargetIsMetExactly) {
  // eta = q / p is the one nonlinear condition; on a constant-p path q = eta p.
  const auto r = run_element_test(elastic(), start(), {constant_p_stage(Target::Eta, 0.9, 5)}, {});
  ASSERT_TRUE(r.completed());
  const Vec6& s = r.steps.back().sigma;
  const double p = (s[0] + s[1] + s[2]) / 3, q = s[0] - 0.5 * (s[1] + s[2]);
  EXPECT_NEAR(p, 1e6, 1e-9 * 1e6);
  EXPECT_NEAR(q / p, 0.9, 1e-9);
}

TEST(ElementMechanics, CutIncrementsAreSubdividedAndStillReachTheTarget) {
  // The material refuses increments above 1e-4: a stage of 3 nominal increments of 1e-3 must be
  // subdivided (halvings recorded in `cuts`) and end exactly at its target.
  for (StepStatus st : {StepStatus::Cut, StepStatus::Failed}) {
    const auto r = run_element_test(elastic(1e-4, st), start(),
                                    {undrained_triaxial_stage(Target::EpsA, 3e-3, 3)}, {});
    ASSERT_TRUE(r.completed()) << r.stages[0].message;
    EXPECT_GT(r.steps.size(), 30u);
    int cuts = 0;
    for (const auto& s : r.steps)
      cuts += s.cuts;
    EXPECT_GT(cuts, 0);
    EXPECT_NEAR(r.steps.back().eps[0], 3e-3, 1e-15);
    for (std::size_t i = 1; i < r.steps.size(); ++i)
      EXPECT_LE(r.steps[i].eps[0] - r.steps[i - 1].eps[0], 1e-4 * (1 + 1e-12));
  }
}

TEST(ElementMechanics, MaterialThatAlwaysFailsStopsTheStageWithItsReason) {
  // Strain-driven, so the status is Failed (not Stalled), and the material's reason is passed on.
  const auto r = run_element_test(
      elastic(0.0, StepStatus::Failed), start(),
      {undrained_triaxial_stage(Target::EpsA, 1e-3, 2), isotropic_stage(Target::P, 2e6, 2)}, {});
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_EQ(r.stages[0].status, StageStatus::Failed);
  EXPECT_NE(r.stages[0].message.find("increment too large for this test material"),
            std::string::npos)
      << r.stages[0].message;
  EXPECT_EQ(r.steps.size(), 1u); // only the initial state
}
