// The fit (docs/calibration.md): free parameters of any registered model, one weighted
// least-squares objective over all paths, NLopt multi-start (BOBYQA from scrambled Halton
// points, Sbplx where BOBYQA fails) cross-checked by a global method (CRS2), then the
// uncertainty at the optimum: finite-difference Jacobian, Gauss-Newton covariance with the
// estimated residual variance, 95 % intervals, correlations, the condition number, and words
// for what the data cannot pin.
#pragma once

#include "clastic/calibration/forward.hpp"
#include "clastic/calibration/observations.hpp"

#include <map>
#include <string>
#include <vector>

namespace clastic {
class Log;
}

namespace clastic::calibration {

/// A free parameter. Its optimisation variable is log(value) when `log` (positive bounds),
/// the value itself otherwise; with `fraction_of` the value is (variable) x (that parameter),
/// so a relation such as kappa < lambda holds by construction (bounds are on the fraction).
struct FreeParameter {
  std::string name;
  double lo = 0, hi = 0;
  bool log = true;
  std::string fraction_of;
};

/// The scale of each residual quantity (residual = (model - observed) / scale).
struct Scales {
  double e = 0.01, eps_v = 1e-3, eps_q = 1e-3, p = 1e6, q = 1e6, breakage = 0.01;
};

struct OptimiserOptions {
  int starts = 20;
  unsigned seed = 1;
  int max_evaluations = 4000; ///< per start
  double tolerance = 1e-12;   ///< relative change of the variables and of the objective
  bool global_check = true;   ///< CRS2 from the whole box, polished by BOBYQA
  bool profiles = true;       ///< profile the objective along each free parameter
  int threads = 1;
};

struct CalibrationSetup {
  std::string model;                        ///< registry name
  std::map<std::string, double> fixed;      ///< real values given (start values of free ones)
  std::map<std::string, std::string> texts; ///< choices given (elasticity, compression, ...)
  std::vector<FreeParameter> free;
  std::vector<Path> paths;
  Scales scales;
  ForwardOptions forward;
  OptimiserOptions optimiser;
};

struct PathFit {
  std::string name;
  std::size_t rows = 0;
  double weight = 0;
  std::map<std::string, double> rms; ///< per quantity, in units of its scale
  double objective = 0;              ///< this path's share
  Replay replay;                     ///< at the optimum
};

struct StartResult {
  std::vector<double> start, end; ///< free parameter values
  double objective = 0;
  int evaluations = 0;
  std::string method; ///< "bobyqa", "sbplx", "crs2+bobyqa"
};

/// The objective along one free parameter, the others re-optimised at each point: points from
/// the optimum towards each bound at 1/32, 1/16, ..., 1 of the way (in the optimisation
/// variable). `delta` = (objective - optimum) / s^2, to compare with chi^2_1(0.95) = 3.84.
struct Profile {
  std::vector<double> value, objective, delta;
  bool bounded_below = true, bounded_above = true; ///< delta reaches 3.84 on that side
};

struct FitResult {
  std::vector<std::string> names;
  std::vector<double> estimate, lower, upper, standard_error;
  std::vector<std::vector<double>> correlation;
  double objective = 0;
  double residual_variance = 0;
  double condition_number = 0;
  std::size_t n_residuals = 0;
  long evaluations = 0;
  std::vector<StartResult> starts;
  std::size_t starts_at_optimum = 0; ///< starts within 1e-6 (relative) of the best objective
  std::vector<PathFit> paths;
  std::vector<Profile> profiles;        ///< one per free parameter (empty if not asked)
  std::vector<std::string> warnings;    ///< identifiability in words
  std::map<std::string, double> values; ///< every real value of the fitted material
};

/// The objective and its residual vector at free values `x` (public for tests and benches).
double objective(const CalibrationSetup& setup, const std::vector<double>& x,
                 std::vector<double>* residuals = nullptr, std::vector<PathFit>* paths = nullptr);

/// Runs the whole calibration. Throws InputError for a free parameter the model does not have,
/// bounds outside its declared ones or a start value outside the free bounds. `log` (may be
/// null) gets a progress line over the starts, the cross-check and the profiles (with ETA).
FitResult calibrate(const CalibrationSetup& setup, const Log* log = nullptr);

} // namespace clastic::calibration
