// The engine-independent parts of the platen test: failure criterion and population runner.
#include "clastic/core/error.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/engine/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace clastic;
using namespace clastic::dem;

TEST(CrushFailure, PeakBeforeTheFirstMajorDropIsTheStrength) {
  // Rise to 10 N, a 30 % dip (not a failure at drop 0.5), a higher peak at 12 N, then a split:
  // the force falls to 2 N. Later, trapped fragments reload to 20 N: not counted.
  FailureDetector f(0.5, 1.0);
  const double u[] = {0, 1, 2, 3, 4, 5, 6, 7};
  const double F[] = {0, 10, 7, 12, 5.9, 2, 20, 25};
  bool failed_at[8];
  for (int i = 0; i < 8; ++i)
    failed_at[i] = f.feed(u[i], F[i]);
  EXPECT_FALSE(failed_at[2]);
  EXPECT_FALSE(failed_at[3]);
  EXPECT_TRUE(failed_at[4]); // 5.9 < 0.5 * 12
  EXPECT_TRUE(failed_at[7]);
  EXPECT_DOUBLE_EQ(f.peak_force(), 12.0);
  EXPECT_DOUBLE_EQ(f.peak_displacement(), 3.0);
}

TEST(CrushFailure, ChatterBelowTheMinimumPeakIsNotFailure) {
  FailureDetector f(0.5, 1.0);
  EXPECT_FALSE(f.feed(0, 0.5));
  EXPECT_FALSE(f.feed(1, 0.0));
  EXPECT_FALSE(f.feed(2, 3.0));
  EXPECT_TRUE(f.feed(3, 1.4));
  EXPECT_THROW(FailureDetector(1.0, 0.0), NumericalError);
}

TEST(CrushPopulation, SameResultsForAnyThreadCountAndDistinctSeeds) {
  // A stand-in for the DEM crush: strength drawn from Weibull(3, 40 MPa) by the grain's seed.
  const auto crush = [](std::size_t, std::uint64_t seed) {
    CrushOutcome c;
    c.failed = true;
    c.strength = 4e7 * Rng(seed).weibull(3.0);
    return c;
  };
  const auto one = run_population(200, 7, 1, crush);
  const auto two = run_population(200, 7, 2, crush);
  ASSERT_EQ(one.grains.size(), 200u);
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(one.grains[i].strength, two.grains[i].strength);
    EXPECT_EQ(one.grains[i].seed, population_seed(7, i));
    seeds.insert(one.grains[i].seed);
  }
  EXPECT_EQ(seeds.size(), 200u);
  EXPECT_EQ(one.mle.m, two.mle.m);
  EXPECT_EQ(one.n_failed, 200u);
  // m within the 95 % profile interval (it holds the truth in 95 % of such samples; this seed
  // is fixed, so the check is deterministic).
  EXPECT_LT(one.mle.m_lo, 3.0);
  EXPECT_GT(one.mle.m_hi, 3.0);
}

TEST(CrushPopulation, ErrorsComeOutOfTheThreadsAndTooFewFailuresGiveNoFit) {
  const auto bad = [](std::size_t i, std::uint64_t) -> CrushOutcome {
    if (i == 5) throw NumericalError("grain 5 blew up");
    return {};
  };
  EXPECT_THROW((void)run_population(10, 1, 2, bad), NumericalError);
  const auto none = [](std::size_t, std::uint64_t) { return CrushOutcome{}; };
  const auto p = run_population(10, 1, 2, none);
  EXPECT_EQ(p.n_failed, 0u);
  EXPECT_EQ(p.rank.n, 0u) << "no Weibull fit from fewer than 3 strengths";
}
