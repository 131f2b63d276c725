// Breakage contours and their Cam Clay ellipses (contours.hpp).
#include "clastic/calibration/contours.hpp"

#include "clastic/core/error.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clastic::calibration {

namespace {

InputError contour_error(const std::string& key, const std::string& value,
                         const std::string& problem, const std::string& allowed) {
  return InputError({"contours", 0, 0}, key, value, problem, allowed);
}

void require_points(const std::vector<ContourPoint>& pts, const std::string& level) {
  if (pts.size() < 3)
    throw contour_error("levels", level, fmt::format("{} crossing points", pts.size()),
                        "levels that at least 3 probes reach (a fit of M and pc)");
}

/// Further breakage of each row in the basis.
std::vector<double> further_breakage(const Path& path, BreakageBasis basis) {
  const Rows& r = path.rows;
  if (r.size() == 0 || r.q.size() != r.size() || r.breakage.size() != r.size())
    throw contour_error("probes." + path.name, fmt::format("{} rows", r.size()),
                        "rows lack p, q or breakage", "rows with p, q and breakage each");
  const double b0 = r.breakage[0];
  if (basis == BreakageBasis::Intact && !(b0 < 1))
    throw contour_error("probes." + path.name, fmt::format("{}", b0), "no bond intact at the start",
                        "breakage below 1 at row 0");
  const double per = basis == BreakageBasis::Intact ? 1.0 / (1.0 - b0) : 1.0;
  std::vector<double> db(r.size());
  for (std::size_t k = 0; k < r.size(); ++k)
    db[k] = (r.breakage[k] - b0) * per;
  return db;
}

/// The ray model at (M, pc) for one point: path length and its derivatives in M and pc
/// (implicit differentiation of F = q^2 + M^2 p (p - pc) = 0 along the ray).
struct RayModel {
  double t, dt_dM, dt_dpc;
};

RayModel ray_model(double M, double pc, const ContourPoint& c) {
  const double t = ray_length(M, pc, c.p0, c.q0, c.dp, c.dq);
  const double p = c.p0 + t * c.dp, q = c.q0 + t * c.dq;
  const double f_t = 2 * q * c.dq + M * M * (2 * p - pc) * c.dp; // = sqrt(discriminant) > 0
  return {t, -2 * M * p * (p - pc) / f_t, M * M * p / f_t};
}

/// Scaled residuals and Jacobian at theta = (M, pc_1..pc_L); false where inadmissible.
bool evaluate(const std::vector<std::vector<ContourPoint>>& levels, const Eigen::VectorXd& theta,
              double scale, Eigen::VectorXd& r, Eigen::MatrixXd& J) {
  if (!(theta.minCoeff() > 0)) return false;
  Eigen::Index i = 0;
  J.setZero();
  for (std::size_t l = 0; l < levels.size(); ++l)
    for (const ContourPoint& c : levels[l]) {
      const RayModel m = ray_model(theta[0], theta[Eigen::Index(l) + 1], c);
      if (!std::isfinite(m.t)) return false;
      r[i] = (m.t - c.t) / scale;
      J(i, 0) = m.dt_dM / scale;
      J(i, Eigen::Index(l) + 1) = m.dt_dpc / scale;
      ++i;
    }
  return true;
}

/// The Jacobian's column norms: J diag(1/d) has unit columns (the parameters' scales differ by
/// seven orders: M ~ 1, pc ~ 1e7 Pa).
Eigen::VectorXd column_norms(const Eigen::MatrixXd& J) {
  return J.colwise().norm().transpose().cwiseMax(1e-300);
}

struct Solution {
  Eigen::VectorXd theta, r;
  Eigen::MatrixXd J;
  double ss = std::numeric_limits<double>::infinity();
  int iterations = 0;
};

/// Levenberg-Marquardt on column-equilibrated Jacobians from `theta` (inadmissible: no solution).
Solution levenberg_marquardt(const std::vector<std::vector<ContourPoint>>& levels,
                             Eigen::VectorXd theta, Eigen::Index n, const ContourOptions& opt) {
  Solution s;
  const Eigen::Index k = theta.size();
  Eigen::VectorXd r(n), rn(n);
  Eigen::MatrixXd J(n, k), Jn(n, k);
  if (!evaluate(levels, theta, opt.scale, r, J)) return s;
  double ss = r.squaredNorm(), lambda = 1e-3;
  int it = 0;
  for (; it < opt.max_iterations && ss > 0; ++it) {
    const Eigen::VectorXd d = column_norms(J);
    const Eigen::MatrixXd Js = J * d.cwiseInverse().asDiagonal();
    const Eigen::MatrixXd A = Js.transpose() * Js;
    const Eigen::VectorXd g = Js.transpose() * r;
    bool accepted = false;
    Eigen::VectorXd step;
    while (!accepted && lambda < 1e16) {
      const Eigen::MatrixXd N = A + lambda * Eigen::MatrixXd::Identity(k, k);
      step = -(N.ldlt().solve(g)).cwiseQuotient(d);
      const Eigen::VectorXd tn = theta + step;
      if (evaluate(levels, tn, opt.scale, rn, Jn) && rn.squaredNorm() < ss) {
        theta = tn;
        std::swap(r, rn);
        std::swap(J, Jn);
        ss = r.squaredNorm();
        lambda = std::max(lambda * 0.1, 1e-12);
        accepted = true;
      } else {
        lambda *= 10;
      }
    }
    if (!accepted) break; // no admissible decrease: at the minimum to rounding
    if ((step.cwiseAbs().array() <= 1e-13 * theta.cwiseAbs().array()).all()) break;
  }
  s.theta = theta;
  s.r = r;
  s.J = J;
  s.ss = ss;
  s.iterations = it;
  return s;
}

/// The pc of the ellipse of this M through (p, q), p > 0.
double pc_through(double M, double p, double q) {
  return p + q * q / (M * M * p);
}

/// The smallest pc with this M whose ellipse holds every ray origin (and with `points`, every
/// point), with a margin.
double enclosing_pc(const std::vector<ContourPoint>& pts, double M, bool points) {
  double pc = 0;
  for (const ContourPoint& c : pts) {
    pc = std::max(pc, pc_through(M, c.p0, c.q0));
    if (points && c.p > 0) pc = std::max(pc, pc_through(M, c.p, c.q));
  }
  return pc * (1 + 1e-3);
}

} // namespace

const char* basis_name(BreakageBasis b) {
  return b == BreakageBasis::Intact ? "intact" : "points";
}

std::vector<ContourPoint> contour_points(const std::vector<Path>& probes, double level,
                                         BreakageBasis basis) {
  if (!(level > 0 && level < 1))
    throw contour_error("levels", fmt::format("{}", level), "a breakage level outside (0, 1)",
                        "a fraction between 0 and 1 (0.02 for 2 %)");
  std::vector<ContourPoint> out;
  for (const Path& path : probes) {
    const std::vector<double> db = further_breakage(path, basis);
    const auto hit = std::find_if(db.begin() + 1, db.end(), [&](double b) { return b >= level; });
    if (hit == db.end()) continue; // never reaches the level
    const auto k = std::size_t(hit - db.begin());
    const double f = (level - db[k - 1]) / (db[k] - db[k - 1]); // db[k-1] < level <= db[k]
    const Rows& r = path.rows;
    ContourPoint c;
    c.probe = path.name;
    c.level = level;
    c.p = r.p[k - 1] + f * (r.p[k] - r.p[k - 1]);
    c.q = r.q[k - 1] + f * (r.q[k] - r.q[k - 1]);
    c.p0 = r.p[0];
    c.q0 = r.q[0];
    c.t = std::hypot(c.p - c.p0, c.q - c.q0);
    if (!(c.t > 0))
      throw contour_error("probes." + path.name, fmt::format("{}", level),
                          "the level is reached at the probe's start",
                          "levels reached after some path length");
    c.dp = (c.p - c.p0) / c.t;
    c.dq = (c.q - c.q0) / c.t;
    out.push_back(c);
  }
  return out;
}

double ray_length(double M, double pc, double p0, double q0, double dp, double dq) {
  // (q0 + t dq)^2 + M^2 (p0 + t dp)(p0 + t dp - pc) = a t^2 + b t + c = 0
  const double m2 = M * M;
  const double a = dq * dq + m2 * dp * dp;
  const double b = 2 * q0 * dq + m2 * (2 * p0 - pc) * dp;
  const double c = q0 * q0 + m2 * p0 * (p0 - pc);
  if (!(c < 0 && p0 > 0 && a > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double root = std::sqrt(b * b - 4 * a * c);          // > |b| since a c < 0
  return b > 0 ? -2 * c / (b + root) : (root - b) / (2 * a); // the positive root, no cancellation
}

AlgebraicFit fit_algebraic(const std::vector<ContourPoint>& points) {
  AlgebraicFit f;
  if (points.size() < 2) return f;
  const auto n = Eigen::Index(points.size());
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const ContourPoint& c = points[std::size_t(i)];
    A(i, 0) = c.p;
    A(i, 1) = -c.p * c.p;
    y[i] = c.q * c.q;
  }
  const Eigen::Vector2d ab = A.colPivHouseholderQr().solve(y);
  if (!(ab[0] > 0 && ab[1] > 0)) return f;
  f.M = std::sqrt(ab[1]);
  f.pc = ab[0] / ab[1];
  f.valid = true;
  return f;
}

EllipseFit fit_rays(const std::vector<std::vector<ContourPoint>>& levels,
                    const ContourOptions& opt) {
  if (levels.empty()) throw contour_error("levels", "", "no breakage level", "one or more levels");
  Eigen::Index n = 0;
  for (const auto& pts : levels) {
    require_points(pts, pts.empty() ? "?" : fmt::format("{}", pts.front().level));
    for (const ContourPoint& c : pts)
      if (!(c.p0 > 0))
        throw contour_error("probes." + c.probe, fmt::format("p0 = {}", c.p0),
                            "a ray origin outside every ellipse", "probes starting at p > 0");
    n += Eigen::Index(pts.size());
  }
  const auto L = Eigen::Index(levels.size());
  // Two deterministic starts: the algebraic fits, and M = 1 with enclosing ellipses.
  double m_alg = 0;
  int valid = 0;
  std::vector<AlgebraicFit> alg;
  for (const auto& pts : levels) {
    alg.push_back(fit_algebraic(pts));
    if (alg.back().valid) m_alg += alg.back().M, ++valid;
  }
  Solution best;
  for (const bool from_algebraic : {true, false}) {
    const double M0 = from_algebraic && valid > 0 ? m_alg / valid : 1.0;
    Eigen::VectorXd theta(L + 1);
    theta[0] = M0;
    for (Eigen::Index l = 0; l < L; ++l) {
      const auto& pts = levels[std::size_t(l)];
      const AlgebraicFit& a = alg[std::size_t(l)];
      theta[l + 1] = from_algebraic && a.valid ? std::max(a.pc, enclosing_pc(pts, M0, false))
                                               : enclosing_pc(pts, M0, true);
    }
    Solution s = levenberg_marquardt(levels, theta, n, opt);
    if (s.ss < best.ss) best = std::move(s);
  }
  if (!std::isfinite(best.ss))
    throw NumericalError("contour fit: no ellipse contains every probe's start");

  EllipseFit fit;
  fit.n_points = std::size_t(n);
  fit.iterations = best.iterations;
  fit.sum_squares = best.ss;
  const double dof = double(n - (L + 1));
  fit.residual_variance = best.ss / dof;
  fit.residuals.assign(best.r.data(), best.r.data() + n);
  const Eigen::VectorXd d = column_norms(best.J);
  const Eigen::MatrixXd Js = best.J * d.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd A = Js.transpose() * Js;
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  if (!(ev[0] > 1e-12 * ev[L]))
    throw NumericalError(fmt::format("contour fit: M and pc are not identified by these points "
                                     "(condition number {:.3g}); probes in more directions are "
                                     "needed",
                                     std::sqrt(ev[L] / std::max(ev[0], 0.0))));
  const Eigen::MatrixXd cov = fit.residual_variance * d.cwiseInverse().asDiagonal() * A.inverse() *
                              d.cwiseInverse().asDiagonal();
  const double t95 = boost::math::quantile(boost::math::students_t(dof), 0.975);
  const auto estimate = [&](Eigen::Index j) {
    const double se = std::sqrt(std::max(cov(j, j), 0.0));
    return Estimate{best.theta[j], se, best.theta[j] - t95 * se, best.theta[j] + t95 * se};
  };
  fit.M = estimate(0);
  for (Eigen::Index l = 0; l < L; ++l)
    fit.pc.push_back(estimate(l + 1));
  fit.covariance.assign(std::size_t(L + 1), std::vector<double>(std::size_t(L + 1)));
  for (Eigen::Index i = 0; i <= L; ++i)
    for (Eigen::Index j = 0; j <= L; ++j)
      fit.covariance[std::size_t(i)][std::size_t(j)] = cov(i, j);
  return fit;
}

ContourComparison compare_levels(const std::vector<std::vector<ContourPoint>>& points,
                                 const ContourOptions& opt) {
  ContourComparison c;
  c.points = points;
  c.shared = fit_rays(points, opt); // checks every level's points
  double ss_separate = 0;
  for (const auto& pts : points) {
    c.levels.push_back(pts.front().level);
    c.separate.push_back(fit_rays({pts}, opt));
    c.algebraic.push_back(fit_algebraic(pts));
    ss_separate += c.separate.back().sum_squares;
  }
  const double n = double(c.shared.n_points), L = double(points.size());
  const double tiny = std::numeric_limits<double>::min();
  const auto aic = [&](double ss, double k) {
    return n * std::log(std::max(ss, tiny) / n) + 2 * (k + 1);
  };
  const auto small_sample = [&](double k) { // infinite where the points cannot carry k
    return n - k - 2 > 0 ? 2 * (k + 1) * (k + 2) / (n - k - 2)
                         : std::numeric_limits<double>::infinity();
  };
  c.aic_shared = aic(c.shared.sum_squares, L + 1);
  c.aic_separate = aic(ss_separate, 2 * L);
  c.aicc_shared = c.aic_shared + small_sample(L + 1);
  c.aicc_separate = c.aic_separate + small_sample(2 * L);
  c.likelihood_ratio = std::max(
      0.0, n * std::log(std::max(c.shared.sum_squares, tiny) / std::max(ss_separate, tiny)));
  if (L > 1) {
    namespace bm = boost::math;
    c.p_value_chi2 = bm::cdf(bm::complement(bm::chi_squared(L - 1), c.likelihood_ratio));
    const double dof = n - 2 * L;
    c.f_statistic = std::max(0.0, c.shared.sum_squares - ss_separate) / (L - 1) /
                    std::max(ss_separate / dof, tiny);
    c.p_value_f = bm::cdf(bm::complement(bm::fisher_f(L - 1, dof), c.f_statistic));
  }
  c.shared_preferred = c.aicc_shared <= c.aicc_separate;
  return c;
}

ContourComparison fit_contours(const std::vector<Path>& probes, const std::vector<double>& levels,
                               BreakageBasis basis, const ContourOptions& opt) {
  std::vector<std::vector<ContourPoint>> points;
  for (const double lv : levels) {
    points.push_back(contour_points(probes, lv, basis));
    require_points(points.back(), fmt::format("{} ({})", lv, basis_name(basis)));
  }
  ContourComparison c = compare_levels(points, opt);
  c.basis = basis;
  return c;
}

} // namespace clastic::calibration
