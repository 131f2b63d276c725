// The consistent tangent of the implicit return (Borja 1991) against central finite
// differences, and the Taylor remainder of the linearisation showing second order.
#include "test_mcc_common.hpp"

#include <gtest/gtest.h>

using namespace clastic::constitutive;
using namespace clastic::constitutive::testing;

namespace {

Vec6 stress_after(const Variant& var, const MccParameters& par, const MaterialState& s,
                  const Vec6& d) {
  const StepResult r = step_of(var, par, tight(), s, d);
  EXPECT_EQ(r.status, StepStatus::Ok) << r.reason;
  return r.state.stress;
}

/// Central differences d sigma / d eps_j with step h (engineering strain components).
Mat6 fd_tangent(const Variant& var, const MccParameters& par, const MaterialState& s, const Vec6& d,
                double h) {
  Mat6 T;
  for (int j = 0; j < 6; ++j) {
    Vec6 dp = d, dm = d;
    dp[j] += h;
    dm[j] -= h;
    T.col(j) = (stress_after(var, par, s, dp) - stress_after(var, par, s, dm)) / (2 * h);
  }
  return T;
}

struct Case {
  Elasticity elasticity;
  bool plastic;
  Variant var = {};
};

class Tangent : public ::testing::TestWithParam<Case> {};

// The FD error is h^2/6 sigma''' ~ 1e-12 / 6 * |D| / (1e-3)^2 ~ 2e-7 |D| for the
// curvature scale 1e-3 of these laws, round-off ~ 1e-16 |sigma| / h ~ 1e-10 |D|, and the local
// Newton at tolerance 1e-12 adds ~1e-8 |D|: 1e-5 of the largest entry is a safe, still sharp
// bound (a missing term such as d v_bar / d eps_v would be ~1e-3 here).
TEST_P(Tangent, MatchesCentralDifferences) {
  const auto [el, plastic, var] = GetParam();
  const MccParameters par = with(var, sand(el));
  const MaterialState s = yielded_3d_state(par, 1.0, var);
  Vec6 d;
  if (plastic) // continue loading: volumetric compression plus general shear
    d << 2.0e-3, -0.4e-3, 0.7e-3, 0.9e-3, -0.6e-3, 0.5e-3;
  else // unload: volumetric extension with shear reversal
    d << -1.0e-3, -0.6e-3, -0.8e-3, -0.3e-3, 0.2e-3, -0.1e-3;
  const StepResult r = step_of(var, par, tight(), s, d);
  ASSERT_EQ(r.status, StepStatus::Ok) << r.reason;
  ASSERT_EQ(r.plastic, plastic);
  const Mat6 fd = fd_tangent(var, par, s, d, 1e-6);
  const double scale = r.tangent.cwiseAbs().maxCoeff();
  EXPECT_LT((r.tangent - fd).cwiseAbs().maxCoeff(), 1e-5 * scale) << "analytic\n"
                                                                  << r.tangent << "\nfd\n"
                                                                  << fd;
}

// Taylor remainder R(h) = |sigma(d + h w) - sigma(d) - h T w| = O(h^2): halving h divides it by
// 4. A wrong tangent leaves an O(h) term and the ratio tends to 2.
TEST_P(Tangent, TaylorRemainderIsSecondOrder) {
  const auto [el, plastic, var] = GetParam();
  const MccParameters par = with(var, sand(el));
  const MaterialState s = yielded_3d_state(par, 1.0, var);
  Vec6 d, w;
  if (plastic)
    d << 2.0e-3, -0.4e-3, 0.7e-3, 0.9e-3, -0.6e-3, 0.5e-3;
  else
    d << -1.0e-3, -0.6e-3, -0.8e-3, -0.3e-3, 0.2e-3, -0.1e-3;
  w << 0.3, -0.2, 0.4, 0.4, 0.6, -0.3; // with a volumetric part: p(eps_v) is the nonlinearity
  w.normalize();
  const StepResult r = step_of(var, par, tight(), s, d);
  ASSERT_EQ(r.status, StepStatus::Ok);
  const auto remainder = [&](double h) {
    return (stress_after(var, par, s, d + h * w) - r.state.stress - h * r.tangent * w).norm();
  };
  for (double h : {2e-4, 1e-4, 5e-5}) {
    const double ratio = remainder(h) / remainder(h / 2);
    EXPECT_NEAR(ratio, 4.0, 0.3) << "h = " << h; // 2nd order: 4 +- O(h) terms (~5 %)
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& i) {
  return std::string(name_of(i.param.elasticity)) + (i.param.plastic ? "_plastic" : "_elastic");
}

std::vector<Case> breakage_cases(const Variant& v) {
  std::vector<Case> c;
  for (Elasticity el :
       {Elasticity::ConstantPoisson, Elasticity::ConstantShear, Elasticity::Hyperelastic})
    if (supports(v, el))
      for (bool plastic : {false, true})
        c.push_back({el, plastic, v});
  return c;
}

INSTANTIATE_TEST_SUITE_P(Mcc, Tangent,
                         ::testing::Values(Case{Elasticity::ConstantPoisson, false},
                                           Case{Elasticity::ConstantPoisson, true},
                                           Case{Elasticity::ConstantShear, false},
                                           Case{Elasticity::ConstantShear, true},
                                           Case{Elasticity::Hyperelastic, false},
                                           Case{Elasticity::Hyperelastic, true}),
                         case_name);
INSTANTIATE_TEST_SUITE_P(BreakageNonAssociated, Tangent,
                         ::testing::ValuesIn(breakage_cases(variants()[1])), case_name);
INSTANTIATE_TEST_SUITE_P(BreakageLnELnP, Tangent,
                         ::testing::ValuesIn(breakage_cases(variants()[2])), case_name);

// The elastic tangent at an isotropic state against the closed forms K = v p / kappa and
// G = 3 K (1 - 2 nu) / (2 (1 + nu)) (Muir Wood 1990, ch. 4); Houlsby at q = 0: K = p / kappa*,
// G = g_ratio p.
TEST(Tangent, ElasticModuliAtIsotropicState) {
  for (Elasticity el :
       {Elasticity::ConstantPoisson, Elasticity::ConstantShear, Elasticity::Hyperelastic}) {
    const MccParameters par = sand(el);
    const MaterialState s = mcc_isotropic_state(par, 2e6, 2.0, 0.8);
    const double p = 2e6, v = 1.8;
    double K = v * p / par.kappa, G = 3 * K * (1 - 2 * par.nu) / (2 * (1 + par.nu));
    if (el == Elasticity::ConstantShear) G = par.G;
    if (el == Elasticity::Hyperelastic) {
      K = p / par.kappa_star;
      G = par.g_ratio * p;
    }
    const Mat6 D = mcc_elastic_tangent(par, s);
    const double lam = K - 2.0 / 3.0 * G;
    Mat6 ref = Mat6::Zero();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        ref(i, j) = lam + (i == j ? 2 * G : 0);
      ref(i + 3, i + 3) = G;
    }
    EXPECT_LT((D - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff())
        << name_of(el) << "\n"
        << D << "\nref\n"
        << ref;
  }
}

} // namespace
