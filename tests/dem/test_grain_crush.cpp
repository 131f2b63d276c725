// The platen test on the DEM engine: a grain with identical bonds and fixed orientation crushes
// in quasi-static equilibrium with consistent breaks and fragments; populations are the same for
// any thread count and survive the packing that carries them between MPI ranks.
#include "clastic/core/error.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/crush/crush.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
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

/// Quasi-static loading: while no bond has broken, the two platen forces agree (the grain's
/// inertia carries only the difference) within 1 % of the force once it exceeds a tenth of the
/// peak. (Breaks release energy and make the test dynamic; the strength uses the mean force.)
void expect_quasi_static(const CrushRun& a) {
  const auto& cu = a.curve;
  int checked = 0;
  for (std::size_t k = 0; k < cu.force.size() && cu.bonds_broken[k] == 0; ++k) {
    if (cu.force[k] > 0.1 * a.outcome.peak_force) {
      EXPECT_NEAR(cu.force_upper[k], cu.force_lower[k], 0.01 * cu.force[k]) << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3);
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
  expect_quasi_static(a);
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
  EXPECT_EQ(r.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
  // The one /breaks layout: ball pairs n x 2 and the grain's index in the population.
  std::vector<std::int64_t> pairs, grain;
  std::vector<double> fn;
  for (std::size_t i = 0; i < two.runs.size(); ++i)
    for (const auto& e : two.runs[i].breaks) {
      pairs.insert(pairs.end(), {e.ball_i, e.ball_j});
      grain.push_back(std::int64_t(i));
      fn.push_back(e.fn);
    }
  ASSERT_FALSE(grain.empty());
  EXPECT_EQ(r.shape("breaks/ball_id"), (std::vector<std::size_t>{grain.size(), 2}));
  EXPECT_EQ(r.integers("breaks/ball_id"), pairs);
  EXPECT_EQ(r.integers("breaks/grain_id"), grain);
  EXPECT_EQ(r.reals("breaks/normal_force"), fn);
  EXPECT_EQ(r.integers("grains/n_fragments").size(), 3u);
  // Seeds bit for bit, above 2^63 too (stored as the int64 of the same bits).
  const auto seeds = r.integers("grains/seed");
  for (std::size_t i = 0; i < seeds.size(); ++i)
    EXPECT_EQ(static_cast<std::uint64_t>(seeds[i]), two.population.grains[i].seed);
  EXPECT_EQ(r.reals("grains/peak_force").size(), 3u);
  EXPECT_EQ(r.reals("weibull/rank/strength").size(), two.population.n_failed);
  EXPECT_EQ(r.reals("curves/grain_1/force"), two.runs[1].curve.force);
  EXPECT_EQ(r.attribute("/grains/strength", "unit"), "Pa");
}

TEST(CrushGrain, RunSurvivesPackingForTheExchangeBetweenRanksBitwise) {
  // What crush_population sends between MPI ranks: a real run (curve, breaks, fragments) packed
  // and unpacked must come back equal in every field; truncated or padded bytes are errors.
  auto c = fast_setup();
  c.bonds.scheme = StrengthScheme::Flaws;
  c.grain.orientation = Orientation::Random;
  const CrushRun a = crush_grain(c.grain, c.bonds, c.platen, 11);
  ASSERT_FALSE(a.breaks.empty());
  ASSERT_FALSE(a.curve.force.empty());
  const std::string bytes = pack_crush_run(a);
  const CrushRun b = unpack_crush_run(bytes);
  EXPECT_EQ(std::memcmp(&a.outcome, &b.outcome, sizeof a.outcome), 0);
  EXPECT_EQ(a.curve.displacement, b.curve.displacement);
  EXPECT_EQ(a.curve.force, b.curve.force);
  EXPECT_EQ(a.curve.force_upper, b.curve.force_upper);
  EXPECT_EQ(a.curve.force_lower, b.curve.force_lower);
  EXPECT_EQ(a.curve.bonds_broken, b.curve.bonds_broken);
  ASSERT_EQ(a.breaks.size(), b.breaks.size());
  EXPECT_EQ(std::memcmp(a.breaks.data(), b.breaks.data(), a.breaks.size() * sizeof(BreakEvent)), 0);
  EXPECT_EQ(a.fragment_sizes, b.fragment_sizes);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.n_balls, b.n_balls);
  EXPECT_EQ(a.n_bonds, b.n_bonds);
  EXPECT_EQ(a.bounding_diameter, b.bounding_diameter);
  EXPECT_THROW((void)unpack_crush_run(bytes.substr(0, bytes.size() - 1)), Error);
  EXPECT_THROW((void)unpack_crush_run(bytes + "x"), Error);
}

TEST(CrushGrain, HertzMindlinBallsCrushQuasiStaticallyAndSofterThanTheLinearBalls) {
  // The grain's balls under the Hertz-Mindlin law (grain.law): quartz-like E = 7e10 Pa,
  // nu = 0.25; the platens are then of the balls' material (docs/dem.md, "Contact laws"). At
  // the overlaps of this test the Hertz contact stiffness 2 E* sqrt(R* delta) is below the
  // linear kn = 4e6 N/m (at delta = 1e-3 d: 1.2e5 N/m), so the platens close further before
  // the grain fails: the platen travel at the peak exceeds the linear grain's. Without a
  // dashpot (restitution 1) the Hertz platen contacts, soft at small overlap, ring at the
  // default speed (measured: platen forces up to 1.5 % apart, 0.45 % at a quarter of the
  // speed; docs/grains.md); Tsuji damping at restitution 0.5 makes the test quasi-static.
  auto c = fast_setup();
  c.platen = PlatenSpec{};
  const auto lin = crush_grain(c.grain, c.bonds, c.platen, 3);
  c.grain.material.contact = HertzMindlinContact::make(7e10, 0.25, 0.5, 0.5);
  const auto a = crush_grain(c.grain, c.bonds, c.platen, 3);
  const auto& o = a.outcome;
  ASSERT_TRUE(o.failed);
  EXPECT_GT(o.peak_force, 5 * c.bonds.normal_strength);
  EXPECT_EQ(std::size_t(o.bonds_broken), a.breaks.size());
  EXPECT_EQ(std::accumulate(a.fragment_sizes.begin(), a.fragment_sizes.end(), 0), 57);
  expect_quasi_static(a);
  // The platen travel to the peak: larger with the softer Hertz contacts.
  const auto travel_at_peak = [](const CrushRun& r) {
    std::size_t kp = 0;
    for (std::size_t k = 0; k < r.curve.force.size(); ++k)
      if (r.curve.force[k] > r.curve.force[kp]) kp = k;
    return r.curve.displacement[kp];
  };
  EXPECT_GT(travel_at_peak(a), travel_at_peak(lin));
}
