// Scene set-up searches through a cell grid (scene_geometry.cpp) give exactly what the
// all-pairs searches they replace gave: the same pairs in the same order, the same first
// overlap reported, the same random placement. References here are those all-pairs loops.
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/dem/io/scene_geometry.hpp"

#include "dem_fixtures.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

using namespace clastic;
using namespace clastic::dem;

namespace {

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_pairs(const Particles& p, const Box& box,
                                                                 double gap) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const Vec3 d = nearest_separation(box, p.x[i], p.x[j]);
      const double reach = p.r[i] + p.r[j] + gap;
      if (dot(d, d) <= reach * reach) out.emplace_back(i, j);
    }
  return out;
}

// Random sequential addition by testing every ball placed so far (the former algorithm).
Particles brute_generate(const GenerateSpec& spec, const Box& box) {
  std::mt19937_64 rng(spec.seed);
  auto uniform = [&rng] { return double(rng() >> 11) * 0x1.0p-53; };
  Particles out;
  const Vec3 len = box.length();
  for (std::size_t k = 0; k < spec.n; ++k) {
    bool placed = false;
    for (long attempt = 0; attempt < spec.max_attempts && !placed; ++attempt) {
      const double r = spec.r_min + (spec.r_max - spec.r_min) * uniform();
      Vec3 c;
      for (int a = 0; a < 3; ++a) {
        const double lo = box.periodic[a] ? box.lo[a] : box.lo[a] + r;
        const double span = box.periodic[a] ? len[a] : len[a] - 2 * r;
        c[a] = lo + span * uniform();
      }
      placed = true;
      for (std::size_t b = 0; b < out.size() && placed; ++b) {
        const Vec3 d = nearest_separation(box, c, out.x[b]);
        placed = dot(d, d) >= (r + out.r[b]) * (r + out.r[b]);
      }
      if (placed) out.add(std::int64_t(k), c, r, spec.density);
    }
  }
  return out;
}

Box box_of(std::array<bool, 3> periodic, Vec3 hi) {
  Box b;
  b.lo = {0, 0, 0};
  b.hi = hi;
  b.periodic = periodic;
  return b;
}

// Periodic, open, mixed; one box only two contact reaches wide along y (every cell a
// neighbour there).
const std::array<bool, 3> kKinds[] = {
    {true, true, true}, {false, false, false}, {true, false, true}};

} // namespace

TEST(EngineSceneGrid, PairsWithinGapEqualBruteForceOnRandomPackings) {
  std::size_t total = 0;
  for (const auto& per : kKinds)
    for (const Vec3 hi : {Vec3{10e-3, 8e-3, 12e-3}, Vec3{10e-3, 2.2e-3, 9e-3}}) {
      const Box box = box_of(per, hi);
      // Overlaps allowed; radii 0.2-0.5 mm.
      const Particles p = clastic::dem::testing::random_balls(1500, box, 0.2e-3, 0.5e-3, 17);
      for (const double gap : {0.0, 0.05e-3, 0.3e-3}) {
        const auto want = brute_pairs(p, box, gap);
        EXPECT_EQ(pairs_within_gap(p, box, gap), want) << "gap " << gap;
        total += want.size();
      }
    }
  EXPECT_GT(total, 10000u); // the packings are dense enough to test something
}

TEST(EngineSceneGrid, GeneratedBallsEqualTheAllPairsPlacement) {
  for (const auto& per : kKinds) {
    const Box box = box_of(per, {6e-3, 5e-3, 7e-3});
    GenerateSpec g;
    g.n = 400;
    g.r_min = 0.2e-3;
    g.r_max = 0.4e-3;
    g.density = 2500;
    g.seed = 9;
    Particles p;
    generate_balls(g, box, p);
    const Particles want = brute_generate(g, box);
    ASSERT_EQ(p.size(), want.size());
    for (std::size_t b = 0; b < p.size(); ++b) {
      ASSERT_EQ(p.x[b], want.x[b]) << b;
      ASSERT_EQ(p.r[b], want.r[b]) << b;
    }
  }
}

TEST(EngineSceneGrid, OverlapCheckNamesTheFirstPairOfTheAllPairsOrder) {
  const auto input = InputFile::parse("particles: {}\n", "grid.yaml");
  const Section sec = input->root().child("particles");
  for (const auto& per : kKinds) {
    const Box box = box_of(per, {8e-3, 8e-3, 8e-3});
    const Particles p = clastic::dem::testing::random_balls(600, box, 0.2e-3, 0.3e-3, 5);
    // The first pair (i, j) of the all-pairs loop that overlaps by more than 1 % of the
    // smaller radius.
    std::string want;
    for (std::size_t i = 0; i < p.size() && want.empty(); ++i)
      for (std::size_t j = i + 1; j < p.size() && want.empty(); ++j) {
        const Vec3 d = nearest_separation(box, p.x[i], p.x[j]);
        const double ov = p.r[i] + p.r[j] - norm(d);
        if (ov > 0.01 * std::min(p.r[i], p.r[j]))
          want =
              "balls " + std::to_string(p.id[i]) + " and " + std::to_string(p.id[j]) + " overlap";
      }
    ASSERT_FALSE(want.empty());
    try {
      check_overlaps(p, box, 0.01, sec);
      FAIL() << "overlaps accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos)
          << e.what() << "\nwant " << want;
    }
  }
}
