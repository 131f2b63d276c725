// Small prepared samples for the sample tests: grains of 13 balls (HCP lattice, cutoff d: a
// ball and its 12 neighbours, 36 bonds, D = 3 d), so that the whole preparation of 20 grains
// (260 balls) runs in seconds; the paper's flaw scheme, e0 = 0.5, shorter expansion and
// stiffness ramp than the defaults (the overlaps of 13-ball grains are small), the default
// equilibrium criteria. ctest runs each test case in its own process, so each sample is
// prepared once in the test case that checks it.
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <string>

namespace clastic::dem::sample_test {

inline constexpr int kSmallGrainBalls = 13;
inline constexpr int kSmallGrainBonds = 36;

inline std::string small_sample_yaml(int n_grains, std::uint64_t seed, double initial_stress,
                                     double e0 = 0.5) {
  return "grain:\n  seed: " + std::to_string(seed) +
         "\n  cutoff_ratio: 1.0\nbond_strength:\n  scheme: flaws\n  normal_strength: 5\n"
         "  shear_strength: 5\nsample:\n  n_grains: " +
         std::to_string(n_grains) + "\n  e0: " + std::to_string(e0) +
         "\n  initial_stress: " + std::to_string(initial_stress) +
         "\n  expansion_steps: 1000\n  relax_steps: 2000\n";
}

inline PrepareSetup small_setup(int n_grains, std::uint64_t seed, double initial_stress,
                                double e0 = 0.5) {
  auto f =
      InputFile::parse(small_sample_yaml(n_grains, seed, initial_stress, e0), "small_sample.yaml");
  return read_prepare_setup(*f);
}

/// A quick sample: 12 small grains with every stage cut short at 600 steps (not in
/// equilibrium), for what needs a sample of the right make-up but not its equilibrium (file
/// round trip, determinism over thread counts). `min_parallel` forces the engine's threaded
/// loops on its 156 balls.
inline PreparedSample quick_sample(std::uint64_t seed, std::size_t min_parallel = 0) {
  PrepareSetup su = small_setup(12, seed, 1e5);
  // The servo stage alone (the stages cut short cannot meet an e0: e_control friction would
  // stop with its unreachable-e0 error).
  su.sample.e_control = SampleSpec::EControl::None;
  su.sample.max_steps = 600;
  su.sample.expansion_steps = 400;
  su.sample.relax_steps = 600;
  su.min_parallel = min_parallel;
  return prepare_sample(su);
}

/// Both equilibrium criteria of a prepared sample, computed here from their definitions
/// (sample_prepare.hpp) on the state as it is: forces, mean ball force / max(mean contact force,
/// kn kinetic_tolerance d) below the sample's tolerance; motion, kinetic energy at most
/// M (kinetic_tolerance d / dt)^2 / 2. With `require_contacts`, a sample without any contact
/// fails (a loose e0 box may have none; a sample under stress must have some).
inline void expect_at_rest(const System& sys, const PrepareSetup& su, double ball_diameter,
                           bool require_contacts) {
  const Vec3 L = box_size(sys);
  const Measures m = measure(sys, L.x * L.y * L.z);
  const double kt = su.sample.kinetic_tolerance, d = ball_diameter;
  double fb = 0, fc = 0, mass = 0;
  for (std::size_t b = 0; b < sys.balls.size(); ++b) {
    fb += norm(sys.balls.f[b]);
    mass += sys.balls.m[b];
  }
  for (std::size_t q = 0; q < sys.pairs().size(); ++q) {
    const auto i = sys.pairs().i[q], j = sys.pairs().j[q];
    if (norm(sys.pair_separation(q)) < sys.balls.r[i] + sys.balls.r[j])
      fc += norm(sys.pair_reaction()[q].f);
  }
  fb /= double(sys.balls.size());
  if (require_contacts) {
    ASSERT_GT(m.n_contacts, 0);
  }
  if (m.n_contacts > 0) fc /= double(m.n_contacts);
  EXPECT_LT(fb / std::max(fc, free_stiffness(su.grain.material.contact, 0.5 * d) * kt * d),
            su.sample.tolerance);
  const double v_ref = kt * d / sys.dt();
  EXPECT_LE(m.kinetic_energy, 0.5 * mass * v_ref * v_ref);
}

} // namespace clastic::dem::sample_test
