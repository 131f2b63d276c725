// The failure criterion of a platen crushing test (crush.hpp).
#include "clastic/dem/crush/crush.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

namespace clastic::dem {

FailureDetector::FailureDetector(double drop_fraction, double min_peak)
    : drop_(drop_fraction), min_peak_(min_peak) {
  if (!(drop_fraction > 0.0 && drop_fraction < 1.0))
    throw NumericalError(fmt::format("failure drop fraction {} is not in (0, 1)", drop_fraction));
}

bool FailureDetector::feed(double displacement, double force) {
  if (failed_) return true;
  if (force > peak_) {
    peak_ = force;
    peak_u_ = displacement;
    return false;
  }
  failed_ = peak_ > min_peak_ && force < (1.0 - drop_) * peak_;
  return failed_;
}

} // namespace clastic::dem
