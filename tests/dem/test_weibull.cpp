// Weibull estimators: against closed forms (an exact-quantile sample), an independent SciPy
// computation on a published data set, and their sampling behaviour over repeated seeds.
#include "clastic/core/error.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/engine/random.hpp"
#include "clastic/dem/grains/weibull.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

using namespace clastic;
using namespace clastic::dem;

namespace {

// Lieblein & Zelen (1956) ball-bearing lives [10^6 revolutions]; references from
// tests/dem/data/weibull_reference.py (SciPy), which also agree with Lawless (2003): 2.102, 81.88.
const std::vector<double> bearings = {17.88, 28.92, 33.00,  41.52,  42.12,  45.60,  48.48, 51.84,
                                      51.96, 54.12, 55.56,  67.80,  68.64,  68.64,  68.88, 84.12,
                                      93.12, 98.64, 105.12, 105.84, 127.92, 128.04, 173.40};

std::vector<double> weibull_sample(std::size_t n, double m, double s0, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> x(n);
  for (auto& v : x)
    v = s0 * rng.weibull(m);
  return x;
}

} // namespace

TEST(Weibull, ChiSquareQuantile) {
  // chi^2_1 quantiles: 1.959963984540054^2 and 2.5758293035489^2 (standard normal quantiles).
  EXPECT_NEAR(chi2_1_quantile(0.95), 3.841458820694124, 1e-12);
  EXPECT_NEAR(chi2_1_quantile(0.99), 6.634896601021214, 1e-11);
}

TEST(Weibull, RankFitIsExactOnTheMeanRankQuantiles) {
  // sigma_i = sigma0 (-ln P_i)^(1/m) with P_i = i / (N + 1) lies exactly on the line.
  const double m = 2.8, s0 = 3.0e7;
  const std::size_t n = 50;
  std::vector<double> x;
  for (std::size_t i = 1; i <= n; ++i)
    x.push_back(s0 * std::pow(-std::log(double(i) / double(n + 1)), 1.0 / m));
  const auto f = weibull_rank_fit(x);
  EXPECT_NEAR(f.m, m, 1e-12 * m);
  EXPECT_NEAR(f.sigma0, s0, 1e-10 * s0);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-14);
  ASSERT_EQ(f.sigma.size(), n);
  EXPECT_GT(f.sigma.front(), f.sigma.back()) << "strongest first";
  EXPECT_DOUBLE_EQ(f.survival.front(), 1.0 / double(n + 1));
}

TEST(Weibull, MatchesScipyOnBallBearingData) {
  const auto r = weibull_rank_fit(bearings);
  // Rank fit: closed-form least squares, identical up to rounding.
  EXPECT_NEAR(r.m, 2.0424534658, 1e-9);
  EXPECT_NEAR(r.sigma0, 82.1938306070, 1e-8);
  EXPECT_NEAR(r.r_squared, 0.9711548575, 1e-9);
  const auto f = weibull_mle_fit(bearings, 0.95);
  // MLE and intervals: both sides solve the same equations to ~1e-12; 1e-8 relative allows
  // for the printed 10 digits and SciPy's bounded inner optimiser (xatol 1e-12).
  EXPECT_NEAR(f.m, 2.1020588752, 1e-8 * 2.1);
  EXPECT_NEAR(f.sigma0, 81.8783340516, 1e-8 * 82);
  EXPECT_NEAR(f.log_likelihood, -113.6912909323, 1e-8);
  EXPECT_NEAR(f.m_lo, 1.5041461597, 1e-8 * 1.5);
  EXPECT_NEAR(f.m_hi, 2.7915351729, 1e-8 * 2.8);
  EXPECT_NEAR(f.sigma0_lo, 65.6990970259, 1e-8 * 66);
  EXPECT_NEAR(f.sigma0_hi, 100.8754055151, 1e-8 * 101);
}

TEST(Weibull, ProfileIntervalEndsLieOnTheLikelihoodCut) {
  const auto x = weibull_sample(40, 3.0, 1.0, 7);
  const auto f = weibull_mle_fit(x, 0.9);
  const double lmax = weibull_profile_loglik_m(x, f.m);
  const double half = 0.5 * chi2_1_quantile(0.9);
  EXPECT_NEAR(weibull_profile_loglik_m(x, f.m_lo), lmax - half, 1e-9);
  EXPECT_NEAR(weibull_profile_loglik_m(x, f.m_hi), lmax - half, 1e-9);
  // The MLE maximises the profile.
  EXPECT_GT(lmax, weibull_profile_loglik_m(x, f.m * (1 + 1e-4)));
  EXPECT_GT(lmax, weibull_profile_loglik_m(x, f.m * (1 - 1e-4)));
  EXPECT_LT(f.m_lo, f.m);
  EXPECT_GT(f.m_hi, f.m);
  EXPECT_LT(f.sigma0_lo, f.sigma0);
  EXPECT_GT(f.sigma0_hi, f.sigma0);
}

TEST(Weibull, InvariantUnderUnits) {
  // Strengths in Pa or MPa: m unchanged, sigma0 and its interval scale.
  const auto x = weibull_sample(30, 2.5, 40.0, 3);
  std::vector<double> y;
  for (double v : x)
    y.push_back(v * 1e6);
  const auto a = weibull_mle_fit(x), b = weibull_mle_fit(y);
  EXPECT_NEAR(a.m, b.m, 1e-10 * a.m);
  EXPECT_NEAR(a.sigma0 * 1e6, b.sigma0, 1e-10 * b.sigma0);
  EXPECT_NEAR(a.sigma0_hi * 1e6, b.sigma0_hi, 1e-9 * b.sigma0_hi);
  EXPECT_NEAR(weibull_rank_fit(x).m, weibull_rank_fit(y).m, 1e-12);
}

TEST(Weibull, RecoversModulusAndScaleOverRepeatedSamples) {
  // R = 400 samples of N = 100 from Weibull(m = 2.8, sigma0 = 30 MPa), each with its own seed.
  // Expected means and spreads from tests/dem/data/weibull_bias.py (NumPy, 20000 samples,
  // independent of our generator and code): m_hat / m has mean 1.0142 and sd 0.081 for the MLE
  // (the upward bias of Thoman, Bain & Antle 1969), mean 0.9515 and sd 0.101 for the rank
  // estimator (least squares of ln(-ln P_s) on ln sigma is biased low); ln(sigma0_hat / sigma0)
  // has mean -0.0015 and sd about 1.05 / (m sqrt N) = 0.0375 for the MLE. Over R the standard
  // error of a mean is sd / 20: accept 4 of them. Coverage of the 95 % profile intervals:
  // binomial sd sqrt(0.95 * 0.05 / R) = 0.011, accept 0.95 +- 0.044. A straight Weibull plot
  // gives a mean R^2 of 0.98 at N = 100 (our 20000-sample run): require above 0.95.
  const double m = 2.8, s0 = 3e7;
  const int R = 400;
  const std::size_t N = 100;
  double sum_ratio = 0, sum_ln_s = 0, sum_rank = 0, sum_r2 = 0;
  int cover_m = 0, cover_s = 0;
  for (int r = 0; r < R; ++r) {
    const auto x = weibull_sample(N, m, s0, derive_seed(2024, std::uint64_t(r)));
    const auto f = weibull_mle_fit(x, 0.95);
    sum_ratio += f.m / m;
    sum_ln_s += std::log(f.sigma0 / s0);
    cover_m += (f.m_lo <= m && m <= f.m_hi) ? 1 : 0;
    cover_s += (f.sigma0_lo <= s0 && s0 <= f.sigma0_hi) ? 1 : 0;
    const auto k = weibull_rank_fit(x);
    sum_rank += k.m / m;
    sum_r2 += k.r_squared;
  }
  EXPECT_NEAR(sum_ratio / R, 1.0142, 4 * 0.081 / 20);
  EXPECT_NEAR(sum_ln_s / R, -0.0015, 4 * 0.0375 / 20);
  EXPECT_NEAR(double(cover_m) / R, 0.95, 0.044);
  EXPECT_NEAR(double(cover_s) / R, 0.95, 0.044);
  EXPECT_NEAR(sum_rank / R, 0.9515, 4 * 0.101 / 20);
  EXPECT_GT(sum_r2 / R, 0.95);
}

TEST(Weibull, RejectsSamplesWithoutAFit) {
  EXPECT_THROW((void)weibull_mle_fit(std::vector<double>{1.0, 2.0}), NumericalError);
  EXPECT_THROW((void)weibull_rank_fit(std::vector<double>{1.0, 1.0, 1.0}), NumericalError);
  EXPECT_THROW((void)weibull_mle_fit(std::vector<double>{1.0, -2.0, 3.0}), NumericalError);
  EXPECT_THROW((void)weibull_mle_fit(bearings, 1.0), NumericalError);
}

TEST(Weibull, WritesBothFitsToARecord) {
  namespace fs = std::filesystem;
  fs::remove_all("weibull_test");
  const auto r = weibull_rank_fit(bearings);
  const auto f = weibull_mle_fit(bearings);
  {
    RecordWriter w("weibull_test/w.h5", "crush");
    write_weibull(w, "weibull", r, f);
    w.commit();
  }
  RecordReader rd("weibull_test/w.h5");
  EXPECT_EQ(rd.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
  EXPECT_EQ(rd.integer_attribute("/weibull/mle", "n"), std::int64_t(f.n));
  EXPECT_EQ(rd.reals("weibull/rank/weibull_modulus"), std::vector<double>{r.m});
  EXPECT_EQ(rd.reals("weibull/mle/weibull_scale_ci"),
            (std::vector<double>{f.sigma0_lo, f.sigma0_hi}));
  EXPECT_EQ(rd.reals("weibull/rank/strength").size(), bearings.size());
  EXPECT_DOUBLE_EQ(rd.real_attribute("/weibull/mle", "confidence"), 0.95);
  EXPECT_EQ(rd.attribute("/weibull/mle/weibull_scale", "unit"), "Pa");
}
