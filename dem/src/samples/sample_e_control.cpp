// The compaction friction search (sample_e_control.hpp): bisection of [0, mu_max] on the sign
// of e(mu_c) - e0, the best evaluation kept.
#include "clastic/dem/samples/sample_e_control.hpp"

#include "clastic/core/error.hpp"

#include <cmath>

namespace clastic::dem {

CompactionSearch search_compaction_friction(double e0, double tolerance, double friction_max,
                                            long max_evaluations,
                                            const CompactionEvaluator& evaluate) {
  CLASTIC_ASSERT(max_evaluations >= 2 && friction_max > 0 && tolerance > 0,
                 "search_compaction_friction: bad arguments");
  CompactionSearch out;
  // Run one evaluation, keep the best so far; true when it meets the tolerance.
  auto run = [&](double mu) {
    out.evaluations.push_back(evaluate(mu));
    const std::size_t k = out.evaluations.size() - 1;
    if (std::abs(out.evaluations[k].e - e0) < std::abs(out.kept().e - e0)) out.best = k;
    out.met = std::abs(out.kept().e - e0) <= tolerance;
    return out.met;
  };
  // The ends: the loosest (mu_max) first, the densest (frictionless) next.
  if (run(friction_max) || run(0.0)) return out;
  const double e_hi = out.evaluations[0].e, e_lo = out.evaluations[1].e;
  if (e0 > std::max(e_hi, e_lo) + tolerance || e0 < std::min(e_hi, e_lo) - tolerance) {
    out.reachable = false;
    return out;
  }
  // Bisection on the sign change: f(mu) = e(mu) - e0 has opposite signs at a and b (or one of
  // them is within the tolerance, which returned above). Each step halves [a, b] and keeps the
  // half with the sign change, whichever way e(mu) runs.
  double a = 0.0, b = friction_max;
  const double fa = e_lo - e0;
  while (long(out.evaluations.size()) < max_evaluations) {
    const double mid = 0.5 * (a + b);
    if (run(mid)) return out;
    const double fm = out.evaluations.back().e - e0;
    if ((fm < 0) == (fa < 0))
      a = mid; // same side as a: the sign change is in [mid, b]
    else
      b = mid;
  }
  return out;
}

} // namespace clastic::dem
