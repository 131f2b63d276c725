// A bond that breaks joins the contact pair list at once, without a neighbour rebuild
// (System::insert_broken_pairs): the list must stay a superset of the touching pairs that are
// not joined by an intact bond, as a fresh build would give.
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/samples/bonded_lattice.hpp"

#include <gtest/gtest.h>

#include <set>
#include <utility>

using namespace clastic::dem;

namespace {

// Pairs (i < j) that touch and have no intact bond, by brute force over all pairs with the
// nearest image (the cell is several grains wide, contacts are far shorter than half of it).
std::set<std::pair<std::uint32_t, std::uint32_t>> touching_unbonded(const System& s) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> intact, out;
  for (std::size_t k = 0; k < s.bonds.size(); ++k)
    if (s.bonds.alive[k]) intact.insert({s.bonds.i[k], s.bonds.j[k]});
  const Vec3 len = s.box.length();
  const std::size_t n = s.balls.size();
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      Vec3 d = s.balls.x[i] - s.balls.x[j];
      for (int a = 0; a < 3; ++a)
        d[a] -= len[a] * std::nearbyint(d[a] / len[a]);
      const double rs = s.balls.r[i] + s.balls.r[j];
      if (dot(d, d) < rs * rs && !intact.count({i, j})) out.insert({i, j});
    }
  return out;
}

} // namespace

TEST(EngineBreaks, BrokenBondsJoinThePairListWithoutARebuild) {
  // The compression of the bonded benchmark on 2 x 2 x 2 grains (456 balls): bonds break from
  // about step 300 on (test BondedLattice.CompressionBreaksBondsWhereGrainsAreLoaded).
  System s;
  BondedLatticeSpec spec;
  spec.n_grains = {2, 2, 2};
  spec.seed = 11;
  spec.strength.normal_strength = spec.strength.shear_strength = 5.0;
  const BondedLattice lat = build_bonded_lattice(spec, s);
  const long steps = 900;
  start_rigid_grains(s, (-0.07 / (double(steps) * lat.dt)) * s.box.length());
  s.init();
  std::size_t checked = 0, breaks_without_rebuild = 0;
  for (long k = 0; k < steps; ++k) {
    const std::size_t nev = s.break_events().size();
    const long nreb = s.n_rebuilds();
    s.step();
    if (s.break_events().size() == nev) continue;
    // Every broken pair is listed right after the step it broke in.
    const auto& p = s.pairs();
    for (std::size_t e = nev; e < s.break_events().size(); ++e) {
      const auto i = std::uint32_t(s.break_events()[e].ball_i); // ids are indices here
      const auto j = std::uint32_t(s.break_events()[e].ball_j);
      bool listed = false;
      for (std::uint32_t q = p.first[i]; q < p.first[i + 1]; ++q)
        listed = listed || p.j[q] == j;
      EXPECT_TRUE(listed) << "bond " << i << "-" << j << " broke at step " << s.step_count();
    }
    if (s.n_rebuilds() == nreb) ++breaks_without_rebuild;
    // The list covers every touching unbonded pair, each through the image it touches by.
    for (const auto& [i, j] : touching_unbonded(s)) {
      bool found = false;
      for (std::uint32_t q = p.first[i]; q < p.first[i + 1]; ++q) {
        if (p.j[q] != j) continue;
        const Vec3 d = s.pair_separation(q);
        const double rs = s.balls.r[i] + s.balls.r[j];
        found = dot(d, d) < rs * rs;
      }
      EXPECT_TRUE(found) << "touching pair " << i << "-" << j << " not listed at step "
                         << s.step_count();
      ++checked;
    }
    // Sorted by (i, j) and the CSR by first member consistent: what the force pass and the
    // history merge rely on.
    for (std::size_t q = 1; q < p.size(); ++q)
      ASSERT_TRUE(p.i[q - 1] < p.i[q] || (p.i[q - 1] == p.i[q] && p.j[q - 1] < p.j[q])) << q;
    for (std::uint32_t b = 0; b < s.balls.size(); ++b)
      for (std::uint32_t k2 = p.first[b]; k2 < p.first[b + 1]; ++k2)
        ASSERT_EQ(p.i[k2], b);
    ASSERT_EQ(p.first.back(), p.size());
  }
  ASSERT_GT(s.break_events().size(), 10u);
  EXPECT_GT(breaks_without_rebuild, 0u); // breaks no longer force a rebuild
  EXPECT_GT(checked, 0u);                // some broken grains touch: the check bit
}
