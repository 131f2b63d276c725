// Sample preparation as the seed paper does it (sample_prepare.hpp): the prepared sample
// reaches the target void ratio and initial stress in equilibrium, strong bonds keep every bond
// intact while the overlaps relax, the final strengths are the scheme's, and the result is
// the same bit for bit for a seed, whatever the thread count.
//
// The full preparation (20 grains) runs once per test process, so every check on it is in one
// test case (ctest runs each case in a process of its own).
#include "test_sample_fixture.hpp"

#include "clastic/dem/checkpoint_io.hpp"
#include "clastic/dem/crush.hpp"
#include "clastic/dem/measures.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

using namespace clastic;
using namespace clastic::dem;

TEST(SamplePrepare, TwentyGrainSampleMeetsEveryTarget) {
  const PreparedSample& p = sample_test::small_sample();
  const PrepareSetup su = sample_test::small_setup();
  const Sample& s = p.sample;
  const System& sys = s.system;
  const int n = 20;

  {
    SCOPED_TRACE("every stage reaches its equilibrium criterion");
    ASSERT_EQ(p.stages.size(), 4u);
    for (const auto& st : p.stages) EXPECT_TRUE(st.converged) << st.name;
    for (std::size_t k = 1; k < 4; ++k) EXPECT_LT(p.stages[k].unbalanced, su.sample.tolerance);
  }
  {
    SCOPED_TRACE("grains, balls, bonds, walls");
    EXPECT_EQ(s.n_grains, n);
    EXPECT_EQ(sys.balls.size(), std::size_t(n) * 57u); // HCP-57 (grain.hpp)
    EXPECT_EQ(sys.bonds.size(), std::size_t(n) * 228u);
    EXPECT_DOUBLE_EQ(s.grain_diameter, 5 * s.ball_diameter);
    long outside = 0, wrong_grain = 0;
    for (std::size_t b = 0; b < sys.balls.size(); ++b) {
      wrong_grain += sys.balls.grain[b] != std::int32_t(b / 57);
      for (int a = 0; a < 3; ++a)
        outside += !(sys.balls.x[b][a] > sys.walls[std::size_t(2 * a)].point[a] &&
                     sys.balls.x[b][a] < sys.walls[std::size_t(2 * a + 1)].point[a]);
    }
    EXPECT_EQ(outside, 0);
    EXPECT_EQ(wrong_grain, 0);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(sys.walls[std::size_t(2 * a)].normal[a], 1.0);
      EXPECT_EQ(sys.walls[std::size_t(2 * a + 1)].normal[a], -1.0);
    }
  }
  {
    SCOPED_TRACE("exo-spheres fill the box of the target void ratio");
    EXPECT_NEAR(p.history.e_macro.front(), 0.5, 1e-12);
    EXPECT_NEAR(p.edge0, box_edge_for(n, s.grain_diameter, 0.5), 1e-18);
    const auto& c = p.exo_centres;
    ASSERT_EQ(c.size(), std::size_t(n));
    double dmin = 1e300;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j) dmin = std::min(dmin, norm(c[i] - c[j]));
    // Overlaps at equilibrium are F / (100 kn): for F ~ 15 N (64 MPa on D_exo^2, the largest
    // wall stress seen with the stiff exo-spheres) 4e-8 m, 1e-4 D_exo; 0.9 D_exo is a loose
    // bound that still catches spheres expanded without contact (e.g. kn x1 or no equilibrium).
    EXPECT_GT(dmin, 0.9 * p.exo_diameter);
  }
  {
    SCOPED_TRACE("target void ratio and initial stress");
    // Measured 0.444 for this sample (seed 5): 20 grains in a box of 3.9 D are loose at e0 (the
    // wall layers), and stage 4 closes the walls until the grains carry 100 kPa. The method
    // does not control e beyond the e0 box (docs/soil-samples.md, "What e0 is reachable"):
    // the bound is 0.1, and the walls only ever close in from the e0 box here (e <= e0).
    EXPECT_NEAR(macro_void_ratio(s), 0.5, 0.1);
    EXPECT_LE(macro_void_ratio(s), 0.5);
    for (const auto& ws : sys.wall_states()) EXPECT_NEAR(ws.stress, 1e5, 0.02 * 1e5);
    const Vec3 L = box_size(sys);
    EXPECT_LT(measure(sys, L.x * L.y * L.z).unbalanced, su.sample.tolerance);
    // Ball-level void ratio, HCP-57 (all balls d): 1 + e_ball = (1 + e) D^3 / (57 d^3).
    const double ratio = std::pow(s.grain_diameter / s.ball_diameter, 3) / 57.0;
    EXPECT_NEAR(ball_void_ratio(sys), (1 + macro_void_ratio(s)) * ratio - 1, 1e-12);
  }
  {
    SCOPED_TRACE("strong bonds break nothing; final strengths are the scheme's");
    EXPECT_EQ(p.stages[2].bonds_broken, 0);
    std::size_t k = 0;
    long mismatched = 0;
    for (int g = 0; g < n; ++g) {
      const BondStrengths bs = draw_bond_strengths(su.bonds, 228, population_seed(su.seed, g));
      for (std::size_t b = 0; b < 228; ++b, ++k)
        mismatched += sys.bonds.tensile[k] != bs.normal[b] || sys.bonds.shear[k] != bs.shear[b] ||
                      sys.bonds.grain[k] != g;
    }
    EXPECT_EQ(mismatched, 0);
    EXPECT_EQ(long(sys.bonds.size() - sys.bonds.n_intact()), p.stages[3].bonds_broken);
  }
}

namespace {
std::string sample_bytes(int threads, std::uint64_t seed) {
  omp_set_num_threads(threads);
  const PreparedSample p = sample_test::quick_sample(seed, 64);
  omp_set_num_threads(omp_get_num_procs());
  StateWriter o;
  p.sample.system.save_state(o);
  return o.bytes();
}
} // namespace

TEST(SamplePrepare, SameSeedGivesTheSameSampleForAnyThreadCount) {
  // Stages cut short (quick_sample): the comparison needs every kind of step, not equilibrium.
  const std::string one = sample_bytes(1, 9), two = sample_bytes(2, 9);
  EXPECT_EQ(one.size(), two.size());
  EXPECT_TRUE(one == two);
  EXPECT_FALSE(one == sample_bytes(1, 10));
}
