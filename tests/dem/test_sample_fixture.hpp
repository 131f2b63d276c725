// A small prepared sample for the sample tests, prepared once per test process (ctest runs each
// test in its own process: one test case holds every check on it), 20 grains
// of HCP-57 with the paper's flaw scheme at e0 = 0.5 and 100 kPa; shorter expansion and
// stiffness ramp than the defaults (2000 and 4000 steps), the same equilibrium criteria.
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/dem/sample_prepare.hpp"

#include <string>

namespace clastic::dem::sample_test {

inline std::string small_sample_yaml(int n_grains, std::uint64_t seed) {
  return "grain:\n  seed: " + std::to_string(seed) +
         "\nbond_strength:\n  scheme: flaws\nsample:\n  n_grains: " + std::to_string(n_grains) +
         "\n  e0: 0.5\n  initial_stress: 1.0e5\n  expansion_steps: 2000\n  relax_steps: 4000\n";
}

inline PrepareSetup small_setup(int n_grains = 20, std::uint64_t seed = 5) {
  auto f = InputFile::parse(small_sample_yaml(n_grains, seed), "small_sample.yaml");
  return read_prepare_setup(*f);
}

inline const PreparedSample& small_sample() {
  static const PreparedSample p = prepare_sample(small_setup());
  return p;
}

/// A quick sample: 12 grains with every stage cut short at 600 steps (not in equilibrium), for
/// what needs a sample of the right make-up but not its equilibrium (file round trip,
/// determinism). `min_parallel` forces the engine's threaded loops on its 684 balls.
inline PreparedSample quick_sample(std::uint64_t seed, std::size_t min_parallel = 0) {
  PrepareSetup su = small_setup(12, seed);
  su.sample.max_steps = 600;
  su.sample.expansion_steps = 400;
  su.sample.relax_steps = 600;
  su.min_parallel = min_parallel;
  return prepare_sample(su);
}

} // namespace clastic::dem::sample_test
