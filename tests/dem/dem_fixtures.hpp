// Small scenes shared by the DEM tests.
#pragma once

#include "clastic/dem/engine/system.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstdint>
#include <random>

namespace clastic::dem::testing {

/// n balls at random (overlaps allowed) in a box; radii uniform in [r_lo, r_hi].
inline Particles random_balls(std::size_t n, Box box, double r_lo, double r_hi, std::uint64_t seed,
                              double vmax = 0) {
  std::mt19937_64 g(seed);
  auto u = [&g] { return double(g() >> 11) * 0x1.0p-53; };
  Particles p;
  const Vec3 l = box.length();
  for (std::size_t b = 0; b < n; ++b) {
    const Vec3 x{box.lo.x + u() * l.x, box.lo.y + u() * l.y, box.lo.z + u() * l.z};
    const Vec3 v{vmax * (2 * u() - 1), vmax * (2 * u() - 1), vmax * (2 * u() - 1)};
    p.add(std::int64_t(b), x, r_lo + (r_hi - r_lo) * u(), 2500.0, v);
  }
  return p;
}

/// Balls on a jittered cubic lattice (no initial overlap) of n^3 sites, spacing a.
inline Particles lattice_balls(int n, double a, double r, double jitter, std::uint64_t seed,
                               double vmax) {
  std::mt19937_64 g(seed);
  auto u = [&g] { return double(g() >> 11) * 0x1.0p-53; };
  Particles p;
  std::int64_t id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 x{(i + 0.5) * a + jitter * (2 * u() - 1), (j + 0.5) * a + jitter * (2 * u() - 1),
                     (k + 0.5) * a + jitter * (2 * u() - 1)};
        const Vec3 v{vmax * (2 * u() - 1), vmax * (2 * u() - 1), vmax * (2 * u() - 1)};
        p.add(id++, x, r, 2500.0, v);
      }
  return p;
}

inline Box periodic_cube(double l) {
  Box b;
  b.lo = {0, 0, 0};
  b.hi = {l, l, l};
  b.periodic = {true, true, true};
  return b;
}

/// The run of `s` used `n` OpenMP threads: its ball ranges are n, and a team of n threads
/// actually runs here. A thread test fails loudly where the environment caps the team
/// (OMP_THREAD_LIMIT=1, OMP_NUM_THREADS) instead of comparing one thread with one thread.
inline void expect_threads(const clastic::dem::System& s, std::size_t n) {
  EXPECT_EQ(s.thread_split().size(), n + 1)
      << "the run planned " << (s.thread_split().empty() ? 0 : s.thread_split().size() - 1)
      << " ball range(s), not " << n;
  int team = 0;
#pragma omp parallel num_threads(static_cast <int>(n))
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  EXPECT_EQ(team, static_cast<int>(n))
      << "an OpenMP team of " << n << " threads runs only " << team
      << " (OMP_THREAD_LIMIT or OMP_NUM_THREADS capping it): the comparison would be of one "
         "thread with one thread";
}

} // namespace clastic::dem::testing
