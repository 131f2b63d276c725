// The platen test on the DEM engine: a grain with identical bonds and fixed orientation crushes
// in quasi-static equilibrium with consistent breaks and fragments; populations are the same for
// any thread count.
#include "clastic/core/record.hpp"
#include "clastic/dem/crush.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>

using namespace clastic;
using namespace clastic::dem;

namespace {

CrushSetup fast_setup() {
  CrushSetup c;
  c.grain.orientation = Orientation::Fixed;
  c.bonds.scheme = StrengthScheme::Constant;
  c.platen.speed = 0.2; // 4x the default: enough for these checks, 4x faster
  c.platen.post_failure_strain = 0.005;
  return c;
}

} // namespace

TEST(CrushGrain, IdenticalBondsAndFixedOrientationCrushInQuasiStaticEquilibrium) {
  // At the default platen speed (quasi-static: docs/grains.md); bitwise reproducibility is
  // checked by the population test below (1 and 2 threads).
  auto c = fast_setup();
  c.platen = PlatenSpec{};
  const auto a = crush_grain(c.grain, c.bonds, c.platen, 3);
  const auto& o = a.outcome;
  ASSERT_TRUE(o.failed);
  const double d = c.grain.ball_diameter;
  // HCP-57 with the c axis along z: height 4 sqrt(2/3) d + d; D = 5 d.
  EXPECT_NEAR(o.initial_gap, (4 * std::sqrt(2.0 / 3.0) + 1) * d, 1e-12 * d);
  EXPECT_NEAR(o.strength, o.peak_force / (25 * d * d), 1e-12 * o.strength);
  // A grain is far stronger than one bond: the load spreads over many bonds in compression.
  EXPECT_GT(o.peak_force, 5 * c.bonds.normal_strength);
  // Every break is an event; the pieces hold every ball.
  EXPECT_EQ(std::size_t(o.bonds_broken), a.breaks.size());
  EXPECT_EQ(std::accumulate(a.fragment_sizes.begin(), a.fragment_sizes.end(), 0), 57);
  EXPECT_EQ(o.largest_fragment, a.fragment_sizes.front());
  EXPECT_GE(o.n_fragments, 2) << "fragments after failure";
  // Quasi-static loading: while no bond has broken, the two platen forces agree (the grain's
  // inertia carries only the difference) within 1 % of the force once it exceeds a tenth of the
  // peak. (Breaks release energy and make the test dynamic; the strength uses the mean force.)
  const auto& cu = a.curve;
  int checked = 0;
  for (std::size_t k = 0; k < cu.force.size() && cu.bonds_broken[k] == 0; ++k) {
    if (cu.force[k] > 0.1 * o.peak_force) {
      EXPECT_NEAR(cu.force_upper[k], cu.force_lower[k], 0.01 * cu.force[k]) << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3);
}

TEST(CrushGrain, PopulationIsTheSameOnOneAndTwoThreadsAndRecorded) {
  auto c = fast_setup();
  c.grain.orientation = Orientation::Random;
  c.bonds.scheme = StrengthScheme::Flaws;
  c.n_grains = 3;
  c.curves = 2;
  c.threads = 1;
  const auto one = crush_population(c);
  c.threads = 2;
  const auto two = crush_population(c);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(one.population.grains[i].peak_force, two.population.grains[i].peak_force);
    EXPECT_EQ(one.population.grains[i].seed, population_seed(c.seed, i));
  }
  EXPECT_EQ(one.population.mle.m, two.population.mle.m);
  EXPECT_TRUE(two.runs[2].curve.force.empty()) << "curves only for the first `curves` grains";
  namespace fs = std::filesystem;
  fs::remove_all("crush_test");
  {
    RecordWriter w("crush_test/c.h5", "crush");
    write_crush_record(w, c, two);
    w.commit();
  }
  RecordReader r("crush_test/c.h5");
  EXPECT_EQ(r.reals("grains/peak_force").size(), 3u);
  EXPECT_EQ(r.reals("weibull/rank/strength").size(), two.population.n_failed);
  EXPECT_EQ(r.reals("curves/grain_1/force"), two.runs[1].curve.force);
  EXPECT_EQ(r.attribute("/grains/strength", "unit"), "Pa");
}
