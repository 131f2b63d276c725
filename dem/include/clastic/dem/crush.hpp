// Single-grain platen crushing (seed paper section 2; McDowell & Bolton 1998; docs/grains.md).
//
// One grain between two rigid platens normal to z; the upper platen moves down at a constant,
// slow speed. The platen force F(displacement) is recorded; the grain's failure is decided by a
// documented criterion (FailureDetector below), and its characteristic stress is
//     sigma = F_peak / D^2,
// D the grain's bounding diameter (5 d for HCP-57): a property of the grain type, the same for
// every orientation, as McDowell & Bolton's d is the nominal grain size. The initial platen gap
// (the grain's height along z, 4.27 d to 5 d for HCP-57 by orientation) is recorded beside it.
//
// This header holds the parts of the protocol that do not depend on the DEM engine: the failure
// criterion and the population runner (seeds, threads, Weibull analysis). The crushing of one
// grain itself needs rigid walls and contact bonds from the engine.
#pragma once

#include "clastic/dem/weibull.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace clastic::dem {

/// Failure criterion of a crushing test, fed one sample of the platen force at a time.
///
/// The grain has failed at the first sample where the force has fallen below
/// (1 - drop_fraction) times the largest force seen so far, provided that largest force exceeds
/// `min_peak` (so that contact chatter before the grain is loaded is not a failure). Its
/// strength is that largest force: the peak before the first major drop, i.e. the first major
/// fracture of the grain (McDowell & Bolton 1998 read the force at the first major split;
/// later peaks from trapped fragments, seed paper section 2, do not count).
class FailureDetector {
public:
  FailureDetector(double drop_fraction, double min_peak);
  /// Feed (platen displacement, platen force); returns true from the sample of failure on.
  bool feed(double displacement, double force);
  [[nodiscard]] bool failed() const { return failed_; }
  [[nodiscard]] double peak_force() const { return peak_; }
  [[nodiscard]] double peak_displacement() const { return peak_u_; }

private:
  double drop_, min_peak_;
  double peak_ = 0, peak_u_ = 0;
  bool failed_ = false;
};

/// What one grain's crushing test gives.
struct CrushOutcome {
  std::uint64_t seed = 0;
  bool failed = false;               ///< false: the test ended (max strain) before the criterion
  double peak_force = 0;             ///< [N]
  double peak_displacement = 0;      ///< platen displacement at the peak [m]
  double strength = 0;               ///< peak_force / D^2 [Pa]
  double initial_gap = 0;            ///< platen gap at first contact = grain height along z [m]
  std::int32_t bonds_broken = 0;     ///< at the end of the test
  std::int32_t n_fragments = 0;      ///< connected pieces over the intact bonds at the end
  std::int32_t largest_fragment = 0; ///< balls in the largest piece at the end
};

/// Seed of grain i of a population with base seed `base_seed` (random.hpp: independent streams,
/// the same for any thread count).
[[nodiscard]] std::uint64_t population_seed(std::uint64_t base_seed, std::size_t i);

struct PopulationOutcome {
  std::vector<CrushOutcome> grains; ///< in grain order, whatever the threads
  std::size_t n_failed = 0;
  WeibullRankFit rank; ///< over the failed grains' strengths
  WeibullMleFit mle;
};

/// Run `crush(i, seed_i)` for i = 0 .. n - 1 on `threads` OpenMP threads (0: the default), each
/// result kept at its index, then fit Weibull statistics to the strengths of the grains that
/// failed. The result does not depend on the thread count when `crush` is a pure function of its
/// arguments. Throws NumericalError if fewer than 3 grains failed.
[[nodiscard]] PopulationOutcome
run_population(std::size_t n, std::uint64_t base_seed, int threads,
               const std::function<CrushOutcome(std::size_t, std::uint64_t)>& crush,
               double confidence = 0.95);

} // namespace clastic::dem
