// Closed elastic strain loops (Zytynski et al. 1978; Houlsby 1985). A square loop in
// (volumetric, shear) strain inside the yield surface, 2,000 increments per leg:
//  - constant Poisson ratio (hypoelastic K = v p / kappa, G = c K): sigma does not return and
//    the loop does net work, the known non-conservative behaviour;
//  - constant G: p depends on eps_v only and s on e only, so the law is path independent and
//    returns the stress (this hypoelastic form happens to be conservative);
//  - Houlsby: stress from a potential, returns to round-off and does no net work.
#include "test_mcc_common.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace clastic::constitutive;
using namespace clastic::constitutive::testing;

namespace {

struct Loop {
  double residual = 0; ///< |sigma_end - sigma_start| / p0
  double work = 0;     ///< closed-loop work / (p0 * strain amplitude), trapezoidal rule
};

Loop run_loop(const MccParameters& par) {
  const double p0 = 1e6;
  MaterialState s = mcc_isotropic_state(par, p0, 4.0, 0.8); // large elastic domain
  const MaterialState s0 = s;
  Vec6 dv, dq;
  dv << 1, 1, 1, 0, 0, 0;
  dv *= 1e-3; // eps_v = 3e-3 per leg
  dq << 0, 0, 0, 0, 0, 1;
  dq *= 6e-3; // gamma_xy = 6e-3 per leg
  const int n = 2000;
  double work = 0;
  for (const Vec6& leg : {Vec6(dv), Vec6(dq), Vec6(-dv), Vec6(-dq)}) {
    for (int i = 0; i < n; ++i) {
      const StepResult r = mcc_step(par, tight(), s, leg / n);
      EXPECT_EQ(r.status, StepStatus::Ok) << r.reason;
      EXPECT_FALSE(r.plastic);
      work += 0.5 * (s.stress + r.state.stress).dot(leg / n);
      s = r.state;
    }
  }
  return {(s.stress - s0.stress).norm() / p0, work / (p0 * 6e-3)};
}

TEST(ElasticLoop, EachElasticity) {
  const Loop cp = run_loop(sand(Elasticity::ConstantPoisson));
  const Loop cg = run_loop(sand(Elasticity::ConstantShear));
  const Loop hy = run_loop(sand(Elasticity::Hyperelastic));
  std::printf("  closed loop: residual |dsigma|/p0, work/(p0 gamma): constant_poisson %.3e %.3e, "
              "constant_shear %.3e %.3e, hyperelastic %.3e %.3e\n",
              cp.residual, cp.work, cg.residual, cg.work, hy.residual, hy.work);
  // Round-off over 8,000 steps is ~1e-13; the trapezoidal work of a path-independent law
  // vanishes on a closed loop up to O(h^2) ~ 1e-10 here.
  EXPECT_LT(hy.residual, 1e-10);
  EXPECT_LT(std::abs(hy.work), 1e-8);
  EXPECT_LT(cg.residual, 1e-10);
  EXPECT_LT(std::abs(cg.work), 1e-8);
  // Constant nu: the shear stress built at one p is released at another. The residual is
  // of the order dG/G * tau ~ (v d eps_v / kappa) * G gamma / p0 ~ 1e-2.
  EXPECT_GT(cp.residual, 1e-3);
  EXPECT_GT(std::abs(cp.work), 1e-4);
}

} // namespace
