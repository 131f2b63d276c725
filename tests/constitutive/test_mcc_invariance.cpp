// Objectivity and units: a random rotation of the start state and of the strain increment
// gives the rotated result; scaling every stress-like input by c (Pa -> kPa) scales every
// stress-like output by c. Both integrators, each elasticity, elastic and plastic steps.
#include "test_mcc_common.hpp"

#include <gtest/gtest.h>

using namespace clastic::constitutive;
using namespace clastic::constitutive::testing;

namespace {

MaterialState rotate(const Eigen::Matrix3d& R, const MaterialState& s) {
  MaterialState o = s;
  o.stress = rotate_stress(R, s.stress);
  o.eps_e = rotate_strain(R, s.eps_e);
  o.eps_p = rotate_strain(R, s.eps_p);
  return o;
}

MccParameters scaled(MccParameters p, double c) {
  p.G *= c;
  p.p_ref *= c;
  p.p_floor *= c;
  p.pc_floor *= c;
  return p;
}

const Elasticity kAll[] = {Elasticity::ConstantPoisson, Elasticity::ConstantShear,
                           Elasticity::Hyperelastic};

Vec6 loading() {
  Vec6 d;
  d << 2.0e-3, -0.4e-3, 0.7e-3, 0.9e-3, -0.6e-3, 0.5e-3;
  return d;
}
Vec6 unloading() {
  Vec6 d;
  d << -1.0e-3, -0.6e-3, -0.8e-3, -0.3e-3, 0.2e-3, -0.1e-3;
  return d;
}

// Tolerance: the implicit return converges to 1e-12 and the explicit one substeps to STOL
// 1e-8 along paths that differ only by round-off, so 1e-9 (implicit) and 1e-7 (explicit) of
// |sigma|; a frame-dependent term (e.g. a Voigt shear counted once instead of twice) is O(1).
TEST(Invariance, RandomRotation) {
  std::mt19937 rng(7);
  for (Elasticity el : kAll) {
    const MccParameters par = sand(el);
    const MaterialState s = yielded_3d_state(par);
    for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
      const double tol = integ == Integrator::Implicit ? 1e-9 : 1e-7;
      for (const Vec6& d : {loading(), unloading()}) {
        for (int k = 0; k < 3; ++k) {
          const Eigen::Matrix3d R = random_rotation(rng);
          const StepResult a = mcc_step(par, tight(integ), s, d);
          const StepResult b = mcc_step(par, tight(integ), rotate(R, s), rotate_strain(R, d));
          ASSERT_EQ(a.status, StepStatus::Ok) << a.reason;
          ASSERT_EQ(b.status, StepStatus::Ok) << b.reason;
          EXPECT_EQ(a.plastic, b.plastic);
          const Vec6 ra = rotate_stress(R, a.state.stress);
          EXPECT_LT((ra - b.state.stress).norm(), tol * ra.norm()) << name_of(el);
          EXPECT_NEAR(pc_of(a.state), pc_of(b.state), tol * pc_of(a.state));
          EXPECT_NEAR(a.state.v, b.state.v, 1e-14);
          // The tangent is objective too: T' (R w) = R (T w) for any strain direction w.
          Vec6 w;
          w << 0.3, -0.2, 0.4, 0.4, 0.6, -0.3;
          const Vec6 lhs = b.tangent * rotate_strain(R, w);
          const Vec6 rhs = rotate_stress(R, a.tangent * w);
          EXPECT_LT((lhs - rhs).norm(), 1e-7 * rhs.norm()) << name_of(el);
        }
      }
    }
  }
}

TEST(Invariance, UnitsPaToKPa) {
  const double c = 1e-3;
  for (Elasticity el : kAll) {
    const MccParameters par = sand(el), park = scaled(par, c);
    const MaterialState s = yielded_3d_state(par);
    MaterialState sk = s;
    sk.stress *= c;
    pc_of(sk) *= c; // eps_e unchanged: p_ref scales with the stresses
    for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
      const double tol = integ == Integrator::Implicit ? 1e-9 : 1e-7;
      for (const Vec6& d : {loading(), unloading()}) {
        const StepResult a = mcc_step(par, tight(integ), s, d);
        const StepResult b = mcc_step(park, tight(integ), sk, d);
        ASSERT_EQ(a.status, StepStatus::Ok) << a.reason;
        ASSERT_EQ(b.status, StepStatus::Ok) << b.reason;
        EXPECT_LT((c * a.state.stress - b.state.stress).norm(), tol * b.state.stress.norm());
        EXPECT_NEAR(c * pc_of(a.state), pc_of(b.state), tol * pc_of(b.state));
        EXPECT_LT((c * a.tangent - b.tangent).norm(), tol * b.tangent.norm());
        EXPECT_LT((a.state.eps_p - b.state.eps_p).norm(), 1e-9 * d.norm());
      }
    }
  }
}

} // namespace
