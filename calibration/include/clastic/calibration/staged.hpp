// The staged estimate (docs/calibration.md): parameters from the classical constructions on
// the observed paths, reported on its own and used as the start of the fit where the input
// gives no start value.
//  - lambda, kappa: least-squares slopes of v against ln p on the isotropic loading and
//    unloading paths (lambda_e, kappa_e: of ln e against ln p);
//  - M: the critical-state plateau of the strain-driven shear probes, the median q / p of the
//    last fifth of each probe's rows, the largest over the probes;
//  - B0, p_B, n_B: the Weibull law of breakage on isotropic loading, ln(-ln(1 - B')) linear in
//    ln p with B' = (B - B0) / (1 - B0) (rows with B' in (1e-3, 0.999)).
#pragma once

#include "clastic/calibration/observations.hpp"

#include <map>
#include <string>
#include <vector>

namespace clastic::calibration {

/// Each estimate the paths allow, by parameter name, with a one-line note of how it was made.
struct StagedEstimate {
  std::map<std::string, double> values;
  std::map<std::string, std::string> notes;
};

StagedEstimate staged_estimate(const std::vector<Path>& paths);

} // namespace clastic::calibration
