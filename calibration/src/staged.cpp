// The staged estimate (staged.hpp).
#include "clastic/calibration/staged.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace clastic::calibration {

namespace {

/// Least-squares slope of y against x (NaN with fewer than 3 points or no spread in x).
double slope(const std::vector<double>& x, const std::vector<double>& y,
             double* intercept = nullptr) {
  const std::size_t n = x.size();
  if (n < 3) return std::nan("");
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i)
    mx += x[i], my += y[i];
  mx /= double(n), my /= double(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i)
    sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0)) return std::nan("");
  const double b = sxy / sxx;
  if (intercept) *intercept = my - b * mx;
  return b;
}

} // namespace

StagedEstimate staged_estimate(const std::vector<Path>& paths) {
  StagedEstimate est;
  std::vector<double> lp_load, v_load, le_load, lp_unload, v_unload, le_unload;
  std::vector<double> lp_b, y_b;
  double b0_min = 1;
  for (const Path& p : paths)
    if (p.control == Control::Isotropic && p.rows.p.back() > p.p0) b0_min = std::min(b0_min, p.b0);
  std::vector<double> plateaus;
  for (const Path& p : paths) {
    const Rows& r = p.rows;
    if (p.control == Control::Isotropic) {
      const bool loading = r.p.back() > p.p0;
      for (std::size_t i = 0; i < r.size(); ++i) {
        if (!(r.p[i] > 0) || !(r.e[i] > 0)) continue;
        (loading ? lp_load : lp_unload).push_back(std::log(r.p[i]));
        (loading ? v_load : v_unload).push_back(1 + r.e[i]);
        (loading ? le_load : le_unload).push_back(std::log(r.e[i]));
        if (loading) {
          const double bp = (r.breakage[i] - b0_min) / (1 - b0_min);
          if (bp > 1e-3 && bp < 0.999) {
            lp_b.push_back(std::log(r.p[i]));
            y_b.push_back(std::log(-std::log(1 - bp)));
          }
        }
      }
    } else if (p.control == Control::ProbeStrain && p.dq > 0) {
      std::vector<double> eta;
      for (std::size_t i = r.size() - std::max<std::size_t>(r.size() / 5, 1); i < r.size(); ++i)
        if (r.p[i] > 0) eta.push_back(r.q[i] / r.p[i]);
      if (!eta.empty()) {
        std::nth_element(eta.begin(), eta.begin() + long(eta.size() / 2), eta.end());
        plateaus.push_back(eta[eta.size() / 2]);
      }
    }
  }
  const auto put = [&](const std::string& name, double v, const std::string& note) {
    if (std::isfinite(v) && v > 0) {
      est.values[name] = v;
      est.notes[name] = note;
    }
  };
  put("lambda", -slope(lp_load, v_load),
      fmt::format("slope of v - ln p, isotropic loading ({} rows)", lp_load.size()));
  put("lambda_e", -slope(lp_load, le_load),
      fmt::format("slope of ln e - ln p, isotropic loading ({} rows)", lp_load.size()));
  put("kappa", -slope(lp_unload, v_unload),
      fmt::format("slope of v - ln p, isotropic unloading ({} rows)", lp_unload.size()));
  put("kappa_e", -slope(lp_unload, le_unload),
      fmt::format("slope of ln e - ln p, isotropic unloading ({} rows)", lp_unload.size()));
  if (!plateaus.empty())
    put("M", *std::max_element(plateaus.begin(), plateaus.end()),
        fmt::format("largest plateau q/p of {} strain-driven shear probe(s)", plateaus.size()));
  double a = 0;
  const double n = slope(lp_b, y_b, &a);
  if (std::isfinite(n) && n > 0) {
    put("n_B", n,
        fmt::format("Weibull slope of breakage on isotropic loading ({} rows)", lp_b.size()));
    put("p_B", std::exp(-a / n), "Weibull scale of breakage on isotropic loading");
    if (b0_min > 0) put("B0", b0_min, "breakage at the start of isotropic loading");
  }
  return est;
}

} // namespace clastic::calibration
