// e0 under an initial stress: the search for the compaction friction (docs/soil-samples.md,
// "e0 under an initial stress").
//
// A loose assembly brought to a stress by servo walls jams at a void ratio set by the friction
// of its contacts during the compaction: frictionless grains pack densest, rougher ones stop
// looser (random close to random loose packing; the usual DEM way to set a density, e.g. Salot,
// Gotteland & Villard 2009, and PFC's servo with friction adjusted during compaction). So the
// preparation compacts its loose start box at a compaction friction mu_c, restores the grains'
// own friction, re-equilibrates at the stress, and searches mu_c in [0, mu_max] for the final e
// to meet e0 within a tolerance. e(mu_c) is not monotone for one placement (each compaction is
// another jammed arrangement), so the search is a bisection on a sign change of e(mu_c) - e0
// between the two ends of the bracket, stopped at the tolerance or after a number of
// evaluations, keeping the best evaluation seen. This file holds the search alone (no DEM): the
// evaluation is a callback, so the logic is tested on functions with known answers.
#pragma once

#include <functional>
#include <vector>

namespace clastic::dem {

/// One evaluation of the compaction friction: what the sample became at mu_c.
struct CompactionEvaluation {
  double friction = 0;     ///< mu_c, the ball-ball friction during the compaction [-]
  double e_compaction = 0; ///< macro void ratio at the end of the compaction at mu_c [-]
  double e = 0;            ///< macro void ratio after the friction restored, at rest [-]
  long steps = 0;          ///< time steps of the compaction and the restoring
  bool converged = false;  ///< both reached equilibrium at the stress before max_steps
  long bonds_broken = 0;   ///< during the evaluation
  double seconds = 0;      ///< wall time of the evaluation
};

struct CompactionSearch {
  std::vector<CompactionEvaluation> evaluations; ///< in the order they ran
  std::size_t best = 0; ///< index of the evaluation closest to e0 (the first of equals)
  bool met = false;     ///< |e_best - e0| <= tolerance
  /// false: e0 lies outside [min, max] of e at the two ends of the bracket by more than the
  /// tolerance (evaluations 0 and 1: mu_c = mu_max, then mu_c = 0); nothing was bisected.
  bool reachable = true;
  [[nodiscard]] const CompactionEvaluation& kept() const { return evaluations.at(best); }
};

/// Evaluate one mu_c (the DEM: compaction from the same start state, restoring, equilibrium).
using CompactionEvaluator = std::function<CompactionEvaluation(double friction)>;

/// The search: evaluate mu_max, then 0 (stopping at either if within `tolerance` of e0); if e0 is
/// between them (within the tolerance) bisect the bracket [0, mu_max] on the sign of e - e0,
/// keeping the half whose ends' e lie on either side of e0, until an evaluation is within the
/// tolerance or `max_evaluations` (>= 2) have run. Either orientation of e(mu_c) is bisected.
[[nodiscard]] CompactionSearch search_compaction_friction(double e0, double tolerance,
                                                          double friction_max, long max_evaluations,
                                                          const CompactionEvaluator& evaluate);

} // namespace clastic::dem
