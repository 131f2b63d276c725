// The forward model of the calibration (docs/calibration.md): each observed path replayed by
// the element-test driver with a trial material, from the path's own start state (p, e and
// breakage as observed; pc from the history before it), under the control the lab used, and the
// model's responses read at the observed rows (matched on the path's control variable).
#pragma once

#include "clastic/calibration/observations.hpp"
#include "clastic/constitutive/model.hpp"

#include <string>
#include <vector>

namespace clastic::calibration {

struct ForwardOptions {
  int increments = 200;  ///< driver increments per path
  double pc_ratio = 1.0; ///< pc at a path's start = pc_ratio x the largest p before it
};

/// The model's responses at the observed rows; `reached` < 1 when the replay stopped early
/// (the rows past it hold the last state reached), with the driver's message.
struct Replay {
  Rows rows;
  double reached = 1.0;
  std::string message;
};

/// Replays `path` with `material`. Never throws for material trouble (a stopped replay).
Replay replay(const constitutive::Material& material, const Path& path, const ForwardOptions& opt);

/// The control variable of a path's rows, the one rows are matched on: p (isotropic), eps_a
/// (oedometric, strain-driven probes), the path length t = dp (p - p0) + dq (q - q0)
/// (stress-controlled probes).
std::vector<double> control_variable(const Path& path, const Rows& rows);

} // namespace clastic::calibration
