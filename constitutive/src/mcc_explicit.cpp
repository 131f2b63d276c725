// Explicit modified-Euler integration of MCC with error control (Sloan, Abbo & Sheng 2001).
#include "mcc_detail.hpp"

namespace clastic::constitutive::detail {

StepResult explicit_step(const MccParameters&, const StepOptions&, const MaterialState& start,
                         double, const Vec6&) {
  StepResult r;
  r.status = StepStatus::Failed;
  r.reason = "explicit integrator: not built yet (use integrator: implicit)";
  r.state = start;
  return r;
}

} // namespace clastic::constitutive::detail
