// Weibull estimators (weibull.hpp). All sums are taken over t_i = ln sigma_i - ln sigma_max so
// that exp(m t_i) <= 1 never overflows, whatever the units of the data.
#include "clastic/dem/grains/weibull.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

namespace clastic::dem {

namespace {

void check_sample(std::span<const double> x) {
  if (x.size() < 3)
    throw NumericalError(fmt::format("a Weibull fit needs at least 3 strengths, got {}", x.size()));
  for (double v : x)
    if (!(v > 0.0) || !std::isfinite(v))
      throw NumericalError(fmt::format("a Weibull fit needs positive finite strengths, got {}", v));
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  if (*lo == *hi)
    throw NumericalError(
        fmt::format("all {} strengths equal {}: the Weibull modulus is unbounded", x.size(), *lo));
}

// Log-strengths shifted by their maximum, and that maximum.
struct Logs {
  std::vector<double> t;
  double c = 0;    // max ln sigma
  double mean = 0; // mean of t
};

Logs logs_of(std::span<const double> x) {
  Logs l;
  l.t.resize(x.size());
  l.c = std::log(*std::max_element(x.begin(), x.end()));
  for (std::size_t i = 0; i < x.size(); ++i)
    l.t[i] = std::log(x[i]) - l.c;
  l.mean = std::accumulate(l.t.begin(), l.t.end(), 0.0) / double(x.size());
  return l;
}

// Profile log-likelihood of m up to the constant -n c - n (weibull.hpp):
//   l_p(m) = n ln m - n ln(S(m) / n) + (m - 1) sum t_i,  S(m) = sum exp(m t_i).
double profile_m(const Logs& l, double m) {
  const double n = double(l.t.size());
  double s = 0;
  for (double t : l.t)
    s += std::exp(m * t);
  return n * std::log(m) - n * std::log(s / n) + (m - 1.0) * n * l.mean;
}

// Score of the profile in m, divided by n: sum t e^{mt} / sum e^{mt} - 1/m - mean t. It
// increases strictly with m (its derivative is the weighted variance of t plus 1/m^2), from
// -inf at m -> 0 to max t - mean t > 0, so it has one root: the MLE.
double score_m(const Logs& l, double m) {
  double s = 0, st = 0;
  for (double t : l.t) {
    const double e = std::exp(m * t);
    s += e;
    st += t * e;
  }
  return st / s - 1.0 / m - l.mean;
}

// Root of an increasing function on [lo, hi] by bisection in ln x (robust: the functions here
// are monotone, and 200 halvings of a bracket over 60 decades reach machine precision).
double bisect_log(const std::function<double(double)>& f, double lo, double hi) {
  double a = std::log(lo), b = std::log(hi);
  for (int it = 0; it < 200 && b - a > 1e-15 * std::max(1.0, std::abs(a)); ++it) {
    const double mid = 0.5 * (a + b);
    (f(std::exp(mid)) < 0 ? a : b) = mid;
  }
  return std::exp(0.5 * (a + b));
}

// Bracket [lo, hi] of the root of increasing f by stepping geometrically out from x0.
std::pair<double, double> bracket(const std::function<double(double)>& f, double x0) {
  double lo = x0, hi = x0;
  for (int k = 0; k < 200 && f(lo) >= 0; ++k)
    lo *= 0.5;
  for (int k = 0; k < 200 && f(hi) <= 0; ++k)
    hi *= 2.0;
  if (f(lo) >= 0 || f(hi) <= 0)
    throw NumericalError("Weibull fit: could not bracket the likelihood equation");
  return {lo, hi};
}

// Root of an increasing function with f(lo) < 0 < f(hi): Newton steps from the geometric
// midpoint, falling back to bisection in ln x whenever a step leaves the shrinking bracket (or
// is not finite). `fdf` returns {f, f'}. Converges in a handful of steps on the smooth, monotone
// likelihood equations here.
template <class F> double newton_bracketed(F fdf, double lo, double hi) {
  double x = std::sqrt(lo * hi);
  for (int it = 0; it < 200; ++it) {
    const auto [f, df] = fdf(x);
    if (f == 0) return x;
    (f < 0 ? lo : hi) = x;
    double xn = x - f / df;
    if (!std::isfinite(xn) || !(xn > lo && xn < hi)) xn = std::sqrt(lo * hi);
    if (std::abs(xn - x) <= 1e-14 * x || hi - lo <= 1e-15 * hi) return xn;
    x = xn;
  }
  return x;
}

// For fixed sigma0 = exp(c + ln_s) the log-likelihood is concave in m; return its maximum
// (up to the same constant as profile_m, so that the two can be compared).
//   l(m, s) = n ln m + m sum u_i - sum e^{m u_i} - sum ln sigma_i,  u_i = ln sigma_i - ln s
// dl/dm = n/m + sum u - sum u e^{m u} decreases in m.
double max_over_m(const Logs& l, double ln_s) {
  const double n = double(l.t.size());
  const double su = n * (l.mean - ln_s);
  const auto neg_dl = [&](double m) {
    double s = 0;
    for (double t : l.t) {
      const double u = t - ln_s;
      if (m * u > 700.0) return std::numeric_limits<double>::infinity();
      s += u * std::exp(m * u);
    }
    return -(n / m + su - s);
  };
  // -dl/dm and its derivative n/m^2 + sum u^2 e^{mu} (> 0).
  const auto fdf = [&](double m) -> std::pair<double, double> {
    double s1 = 0, s2 = 0;
    for (double t : l.t) {
      const double u = t - ln_s;
      if (m * u > 700.0) return {std::numeric_limits<double>::infinity(), 0.0};
      const double e = std::exp(m * u);
      s1 += u * e;
      s2 += u * u * e;
    }
    return {-(n / m + su - s1), n / (m * m) + s2};
  };
  const auto [lo, hi] = bracket(neg_dl, 1.0);
  const double m = newton_bracketed(fdf, lo, hi);
  double se = 0;
  for (double t : l.t)
    se += std::exp(m * (t - ln_s));
  // With sum ln sigma_i = sum t_i + n c, l(m, s) = n ln m + m su - se - n mean - n c; adding
  // n c + n puts it on the scale of profile_m (whose omitted constant is -n c - n).
  return n * std::log(m) + m * su - se - n * l.mean + n;
}

} // namespace

double chi2_1_quantile(double c) {
  if (!(c > 0.0 && c < 1.0)) throw NumericalError(fmt::format("confidence {} is not in (0, 1)", c));
  // z with Phi(z) = (1 + c) / 2, Phi(z) = erfc(-z / sqrt 2) / 2, by bisection (monotone).
  const double target = 0.5 * (1.0 + c);
  double a = 0.0, b = 40.0;
  for (int it = 0; it < 200; ++it) {
    const double z = 0.5 * (a + b);
    (0.5 * std::erfc(-z / std::sqrt(2.0)) < target ? a : b) = z;
  }
  const double z = 0.5 * (a + b);
  return z * z;
}

double weibull_profile_loglik_m(std::span<const double> strengths, double m) {
  check_sample(strengths);
  return profile_m(logs_of(strengths), m);
}

WeibullRankFit weibull_rank_fit(std::span<const double> strengths) {
  check_sample(strengths);
  WeibullRankFit f;
  f.n = strengths.size();
  f.sigma.assign(strengths.begin(), strengths.end());
  std::sort(f.sigma.begin(), f.sigma.end(), std::greater<>());
  const double n = double(f.n);
  f.survival.resize(f.n);
  // Least squares of y = ln(-ln P_s,i) on x = ln sigma_i, in centred form.
  std::vector<double> x(f.n), y(f.n);
  for (std::size_t i = 0; i < f.n; ++i) {
    f.survival[i] = double(i + 1) / (n + 1.0);
    x[i] = std::log(f.sigma[i]);
    y[i] = std::log(-std::log(f.survival[i]));
  }
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  f.m = sxy / sxx;
  // y = m x + c with c = my - m mx, and sigma0 = exp(-c / m) = exp(mx - my / m).
  f.sigma0 = std::exp(mx - my / f.m);
  f.r_squared = sxy * sxy / (sxx * syy);
  return f;
}

WeibullMleFit weibull_mle_fit(std::span<const double> strengths, double confidence) {
  check_sample(strengths);
  const double chi2 = chi2_1_quantile(confidence);
  const Logs l = logs_of(strengths);
  const double n = double(l.t.size());
  WeibullMleFit f;
  f.n = l.t.size();
  f.confidence = confidence;

  const auto score = [&](double m) { return score_m(l, m); };
  // Score and its derivative: the e^{mt}-weighted variance of t plus 1/m^2.
  const auto score_fdf = [&](double m) -> std::pair<double, double> {
    double s0 = 0, s1 = 0, s2 = 0;
    for (double t : l.t) {
      const double e = std::exp(m * t);
      s0 += e;
      s1 += t * e;
      s2 += t * t * e;
    }
    const double mean_w = s1 / s0;
    return {mean_w - 1.0 / m - l.mean, s2 / s0 - mean_w * mean_w + 1.0 / (m * m)};
  };
  {
    const auto [lo, hi] = bracket(score, 1.0);
    f.m = newton_bracketed(score_fdf, lo, hi);
  }
  // sigma0^m = (1/n) sum sigma_i^m  =>  ln sigma0 = c + ln(S(m) / n) / m.
  double s = 0;
  for (double t : l.t)
    s += std::exp(f.m * t);
  const double ln_s_hat = std::log(s / n) / f.m; // relative to c
  f.sigma0 = std::exp(l.c + ln_s_hat);
  const double lmax = profile_m(l, f.m);
  f.log_likelihood = lmax - n * l.c - n;

  // Interval of m: l_p is concave in m (l_p'' = -n/m^2 - n Var_w(t) < 0), so each side of the
  // maximum crosses lmax - chi2/2 once.
  const double cut = lmax - 0.5 * chi2;
  const auto below_m = [&](double m) { return profile_m(l, m) - cut; }; // > 0 inside
  {
    const auto lower = [&](double m) { return below_m(m); };  // increasing on (0, m_hat]
    const auto upper = [&](double m) { return -below_m(m); }; // increasing on [m_hat, inf)
    double lo = f.m;
    for (int k = 0; k < 200 && below_m(lo) > 0; ++k)
      lo *= 0.9;
    double hi = f.m;
    for (int k = 0; k < 200 && below_m(hi) > 0; ++k)
      hi *= 1.1;
    f.m_lo = bisect_log(lower, lo, f.m);
    f.m_hi = bisect_log(upper, f.m, hi);
  }
  // Interval of sigma0: the profile over m at fixed ln s, stepped out from ln s_hat in steps
  // of the asymptotic standard deviation of ln sigma0, about 1.05 / (m sqrt n).
  {
    const double step = 1.05 / (f.m * std::sqrt(n));
    const auto inside = [&](double ln_s) { return max_over_m(l, ln_s) - cut; };
    double a = ln_s_hat, b = ln_s_hat;
    for (int k = 0; k < 200 && inside(a) > 0; ++k)
      a -= step;
    for (int k = 0; k < 200 && inside(b) > 0; ++k)
      b += step;
    const auto solve = [&](double out, double in) {
      for (int it = 0; it < 200 && std::abs(in - out) > 1e-14; ++it) {
        const double mid = 0.5 * (in + out);
        (inside(mid) > 0 ? in : out) = mid;
      }
      return 0.5 * (in + out);
    };
    f.sigma0_lo = std::exp(l.c + solve(a, ln_s_hat));
    f.sigma0_hi = std::exp(l.c + solve(b, ln_s_hat));
  }
  return f;
}

} // namespace clastic::dem
