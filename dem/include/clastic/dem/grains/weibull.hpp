// Weibull statistics of grain strengths (McDowell & Bolton 1998; seed paper Fig. 2).
//
// Survival probability of a grain at characteristic stress sigma:
//     P_s(sigma) = exp[-(sigma / sigma0)^m]
// so that ln(-ln P_s) = m ln sigma - m ln sigma0 is a straight line of slope m.
//
// Two estimators, both reported:
//  - rank (the paper's): sort the N strengths, strongest first (i = 1), give the i-th the
//    mean-rank survival P_s,i = i / (N + 1), and fit ln(-ln P_s,i) = m ln sigma_i + c by least
//    squares (ordinate on abscissa); sigma0 = exp(-c / m); R^2 of that fit.
//  - maximum likelihood: (m, sigma0) maximising
//        l = N ln m - N m ln sigma0 + (m - 1) sum ln sigma_i - sum (sigma_i / sigma0)^m,
//    with confidence intervals from the profile likelihood: the set where
//    2 [l_max - l_profile] <= chi^2_1(confidence) (likelihood-ratio intervals; Lawless 2003,
//    Statistical Models and Methods for Lifetime Data, ch. 5). They respect m > 0, sigma0 > 0
//    and need no large-N normality of the estimates themselves.
// The MLE of m is biased upwards for small N (Thoman, Bain & Antle 1969, Technometrics 11:
// about 1.4 % at N = 100; docs/grains.md gives our measured bias of both estimators). Neither
// estimate is corrected.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace clastic {
class RecordWriter;
}

namespace clastic::dem {

struct WeibullRankFit {
  std::size_t n = 0;
  double m = 0;                 ///< slope of ln(-ln P_s) on ln sigma [-]
  double sigma0 = 0;            ///< characteristic strength (P_s = 1/e) [unit of the data]
  double r_squared = 0;         ///< coefficient of determination of the straight-line fit [-]
  std::vector<double> sigma;    ///< the strengths, strongest first
  std::vector<double> survival; ///< P_s,i = i / (N + 1), matching `sigma`
};

struct WeibullMleFit {
  std::size_t n = 0;
  double m = 0, sigma0 = 0;
  double confidence = 0.95;            ///< of the intervals below
  double m_lo = 0, m_hi = 0;           ///< profile-likelihood interval of m
  double sigma0_lo = 0, sigma0_hi = 0; ///< profile-likelihood interval of sigma0
  double log_likelihood = 0;           ///< l at the maximum
};

/// Rank estimator. Needs N >= 3 positive, finite strengths, not all equal (NumericalError).
[[nodiscard]] WeibullRankFit weibull_rank_fit(std::span<const double> strengths);

/// Maximum likelihood with profile-likelihood intervals at `confidence` in (0, 1). Same input
/// requirements as the rank fit.
[[nodiscard]] WeibullMleFit weibull_mle_fit(std::span<const double> strengths,
                                            double confidence = 0.95);

/// Profile log-likelihood of m (sigma0 maximised out), up to a constant: for tests and plots.
[[nodiscard]] double weibull_profile_loglik_m(std::span<const double> strengths, double m);

/// Quantile of the chi-square distribution with one degree of freedom: (Phi^-1((1 + c) / 2))^2.
[[nodiscard]] double chi2_1_quantile(double c);

/// Write both fits under `group` (e.g. "weibull"): group/rank/{weibull_modulus, weibull_scale,
/// r_squared, strength, survival_probability} and group/mle/{weibull_modulus, weibull_scale,
/// weibull_modulus_ci, weibull_scale_ci} with attributes n and confidence. Strengths in Pa.
void write_weibull(RecordWriter& w, const std::string& group, const WeibullRankFit& rank,
                   const WeibullMleFit& mle);

} // namespace clastic::dem
