// Yield surfaces from breakage contours (issue 15, item 7; docs/calibration-contours.md): the
// points where each probe of a fan first reaches a level of further breakage, and Cam Clay
// ellipses q^2 = M^2 p (pc - p) fitted to them by the residual along each probe's ray from its
// branch point, with the algebraic least squares (clastic-plot's fit_algebraic) reported beside;
// levels fitted jointly with one shared M (one pc per level) against one M per level, compared by
// AIC and a likelihood-ratio test.
#pragma once

#include "clastic/calibration/observations.hpp"

#include <string>
#include <vector>

namespace clastic::calibration {

/// How further breakage is counted from a probe's start (B0 = breakage of row 0).
enum class BreakageBasis {
  Intact, ///< (B - B0) / (1 - B0): a fraction of the bonds intact at the probe's start
  Points, ///< B - B0: a fraction of all bonds (percentage points)
};

const char* basis_name(BreakageBasis b);

/// Where a probe first reaches a level, on the ray from its start through that point.
struct ContourPoint {
  std::string probe;
  double level = 0;
  double p = 0, q = 0;   ///< the crossing
  double p0 = 0, q0 = 0; ///< the probe's start (the ray's origin)
  double dp = 0, dq = 0; ///< unit direction of the ray
  double t = 0;          ///< path length from the start to the crossing
};

/// The crossing of each probe with `level` (a fraction in (0, 1) of `basis`): the first row at
/// or above the level, interpolated linearly with the row before it. A probe that never reaches
/// the level contributes no point. The ray runs from row 0 through the crossing (for a straight
/// probe: its own direction). Throws InputError for a level outside (0, 1) or a probe with rows
/// lacking p, q or breakage.
std::vector<ContourPoint> contour_points(const std::vector<Path>& probes, double level,
                                         BreakageBasis basis);

/// Path length t > 0 from (p0, q0) along the unit direction (dp, dq) to the ellipse
/// q^2 = M^2 p (pc - p), in closed form; NaN when (p0, q0) is not strictly inside the ellipse.
double ray_length(double M, double pc, double p0, double q0, double dp, double dq);

struct ContourOptions {
  double scale = 1.0;       ///< residual = (t_model - t_observed) / scale
  int max_iterations = 200; ///< Levenberg-Marquardt iterations per start
};

struct Estimate {
  double value = 0, standard_error = 0, lower = 0, upper = 0; ///< 95 % interval (Student t)
};

/// A ray fit of one M and one pc per level (one level: the plain (M, pc) fit).
struct EllipseFit {
  Estimate M;
  std::vector<Estimate> pc;                    ///< one per level, in the order given
  std::vector<std::vector<double>> covariance; ///< Gauss-Newton, order (M, pc...)
  double sum_squares = 0;                      ///< of the scaled residuals
  double residual_variance = 0;                ///< sum_squares / (points - parameters)
  std::size_t n_points = 0;
  std::vector<double> residuals; ///< scaled, levels after each other, points in their order
  int iterations = 0;            ///< of the start that won
};

/// The algebraic least squares (tools/plot yield_surface.fit_algebraic): q^2 = a p - b p^2 linear
/// in (a, b) = (M^2 pc, M^2); `valid` is false where a or b is not positive (no ellipse).
struct AlgebraicFit {
  double M = 0, pc = 0;
  bool valid = false;
};

/// Ray fit of a shared M and one pc per point set (Levenberg-Marquardt from two deterministic
/// starts). Throws InputError for a set of fewer than 3 points or a ray origin not at p0 > 0,
/// NumericalError where no admissible fit is found or the points do not pin both M and pc
/// (e.g. all on one ray).
EllipseFit fit_rays(const std::vector<std::vector<ContourPoint>>& levels,
                    const ContourOptions& opt = {});

AlgebraicFit fit_algebraic(const std::vector<ContourPoint>& points);

/// Shared M against one M per level, with one residual variance over all levels: AIC =
/// n ln(SS / n) + 2 K (K = ellipse parameters + 1), AICc = AIC + 2 K (K + 1) / (n - K - 1) (the
/// small-sample form, which decides: eight probes give eight points a level). The likelihood
/// ratio LR = n ln(SS_shared / SS_separate) with its asymptotic chi^2 (levels - 1) p-value, and
/// its small-sample form, F = ((SS_shared - SS_separate) / (levels - 1)) / (SS_separate /
/// (n - 2 levels)) with F(levels - 1, n - 2 levels).
struct ContourComparison {
  std::vector<double> levels;
  BreakageBasis basis = BreakageBasis::Intact;   ///< as given to fit_contours
  std::vector<std::vector<ContourPoint>> points; ///< per level
  EllipseFit shared;                             ///< one M, one pc per level
  std::vector<EllipseFit> separate;              ///< one (M, pc) per level
  std::vector<AlgebraicFit> algebraic;           ///< per level, for comparison
  double aic_shared = 0, aic_separate = 0, aicc_shared = 0, aicc_separate = 0;
  double likelihood_ratio = 0, p_value_chi2 = 1;
  double f_statistic = 0, p_value_f = 1;
  bool shared_preferred = true; ///< by AICc (ties: the simpler, shared model)
};

ContourComparison compare_levels(const std::vector<std::vector<ContourPoint>>& points,
                                 const ContourOptions& opt = {});

/// contour_points at each level, then compare_levels.
ContourComparison fit_contours(const std::vector<Path>& probes, const std::vector<double>& levels,
                               BreakageBasis basis, const ContourOptions& opt = {});

} // namespace clastic::calibration
