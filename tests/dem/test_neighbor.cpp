// The neighbour search finds exactly the brute-force set of pairs within reach, on random
// polydisperse packings in periodic and open domains; and, while a system moves and deforms,
// no touching pair is ever missing from the list between rebuilds.
#include "clastic/dem/engine/neighbor.hpp"
#include "clastic/dem/engine/system.hpp"

#include "dem_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

using namespace clastic::dem;
using clastic::dem::testing::random_balls;

namespace {

using PairSet = std::set<std::tuple<std::uint32_t, std::uint32_t, int>>;

// All pairs (i < j) within r_i + r_j + skin under the minimum image (periodic axes).
PairSet brute_force(const Particles& p, const Box& box, double skin) {
  PairSet out;
  const Vec3 l = box.length();
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[i] - p.x[j];
      int s[3] = {0, 0, 0};
      for (int k = 0; k < 3; ++k)
        if (box.periodic[k]) {
          if (d[k] > 0.5 * l[k]) s[k] = -1;
          if (d[k] < -0.5 * l[k]) s[k] = 1;
          d[k] += s[k] * l[k];
        }
      const double reach = p.r[i] + p.r[j] + skin;
      if (dot(d, d) < reach * reach) out.insert({i, j, image_code(s[0], s[1], s[2])});
    }
  return out;
}

PairSet listed(const PairList& pl) {
  PairSet out;
  for (std::size_t q = 0; q < pl.size(); ++q)
    out.insert({pl.i[q], pl.j[q], int(pl.image[q])});
  return out;
}

} // namespace

TEST(Neighbor, EqualsBruteForceOnRandomPeriodicPackings) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Box box = clastic::dem::testing::periodic_cube(6e-3);
    box.hi.y = 7.3e-3; // not a cube
    auto p = random_balls(1500, box, 0.2e-3, 0.5e-3, seed);
    const double skin = 0.1e-3;
    NeighborSearch ns(skin);
    PairList pl;
    ns.build(p, box, pl);
    const auto ref = brute_force(p, box, skin);
    ASSERT_GT(ref.size(), 1000u);
    EXPECT_EQ(listed(pl), ref) << "seed " << seed;
    // Sorted by (i, j), and the CSR by first member (what the force pass walks) lists each pair
    // once, under its first member.
    for (std::size_t q = 1; q < pl.size(); ++q)
      ASSERT_TRUE(pl.i[q - 1] < pl.i[q] || (pl.i[q - 1] == pl.i[q] && pl.j[q - 1] < pl.j[q]));
    std::size_t n_i = 0;
    for (std::uint32_t b = 0; b < p.size(); ++b)
      for (auto k = pl.first[b]; k < pl.first[b + 1]; ++k) {
        ASSERT_EQ(pl.i[k], b);
        ++n_i;
      }
    EXPECT_EQ(n_i, pl.size());
  }
}

TEST(Neighbor, EqualsBruteForceInAnOpenDomainAndMixedAxes) {
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {5e-3, 4e-3, 9e-3};
  for (int mixed = 0; mixed < 2; ++mixed) {
    box.periodic = {mixed == 1, false, mixed == 1};
    auto p = random_balls(1200, box, 0.15e-3, 0.45e-3, 7 + mixed);
    NeighborSearch ns(0.05e-3);
    PairList pl;
    ns.build(p, box, pl);
    EXPECT_EQ(listed(pl), brute_force(p, box, 0.05e-3)) << "mixed " << mixed;
  }
}

TEST(Neighbor, NoTouchingPairIsMissedWhileTheSystemMovesAndTheBoxShrinks) {
  System s;
  s.box = clastic::dem::testing::periodic_cube(8e-3);
  s.balls = clastic::dem::testing::lattice_balls(8, 1e-3, 0.45e-3, 0.03e-3, 11, 0.5);
  s.set_contact_law({2000, 0, 0, 0, 0});
  s.set_time_step(2e-6);
  s.set_skin(0.05e-3);
  // Strong shrink (20 % in 1500 steps) to exercise the deformation term of the criterion.
  s.set_box_velocity(-0.2 * 8e-3 / (1500 * 2e-6) * Vec3{1, 1, 1});
  s.init();
  for (int k = 0; k < 1500; ++k) {
    s.step();
    if (k % 25 != 0) continue;
    const auto listed_now = listed(s.pairs());
    for (const auto& [i, j, img] : brute_force(s.balls, s.box, 0.0)) {
      // The list may carry the pair through a different code only if both name the same image.
      bool found = listed_now.count({i, j, img}) > 0;
      if (!found)
        for (int c = 0; c < 27 && !found; ++c) {
          if (!listed_now.count({i, j, c})) continue;
          const Vec3 d = s.balls.x[i] - s.balls.x[j] + s.image_shift(std::uint8_t(c));
          found = norm(d) < s.balls.r[i] + s.balls.r[j];
        }
      ASSERT_TRUE(found) << "pair " << i << "," << j << " missed at step " << k;
    }
  }
  EXPECT_GT(s.n_rebuilds(), 3);
}
