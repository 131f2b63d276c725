// Grain geometry: lattice counts and shapes against closed-form lattice geometry (the counts
// and shapes tabulated in docs/grains.md, section 1).
#include "clastic/dem/engine/random.hpp"
#include "clastic/dem/grains/grain.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace clastic::dem;

namespace {

constexpr double d = 1e-4; // 0.1 mm balls: D = 0.5 mm for HCP-57

GrainSpec spec(Lattice l, double cutoff, Orientation o = Orientation::Fixed, double omit = 0) {
  GrainSpec s;
  s.lattice = l;
  s.ball_diameter = d;
  s.cutoff_ratio = cutoff;
  s.orientation = o;
  s.omit_fraction = omit;
  return s;
}

std::vector<int> bonds_per_ball(const Grain& g) {
  std::vector<int> k(g.n_balls(), 0);
  for (const auto& b : g.bonds) {
    ++k[static_cast<std::size_t>(b[0])];
    ++k[static_cast<std::size_t>(b[1])];
  }
  return k;
}

double extent(const Grain& g, int axis) {
  double lo = 1e300, hi = -1e300;
  for (const auto& c : g.centres) {
    lo = std::min(lo, c[axis]);
    hi = std::max(hi, c[axis]);
  }
  return hi - lo + 2 * g.radius;
}

} // namespace

TEST(GrainLattice, ShellCountsMatchTheLatticeGeometry) {
  // Cumulative site counts within r of a site (nearest neighbour distance 1). HCP shells at
  // 1, sqrt2, sqrt(8/3), sqrt3, sqrt(11/3), 2 hold 12, 6, 2, 18, 12, 6 sites; FCC at 1, sqrt2,
  // sqrt3, 2, sqrt5 hold 12, 6, 24, 12, 24; SC at 1, sqrt2, sqrt3, 2, sqrt5 hold 6, 12, 8, 6, 24.
  const auto count = [](Lattice l, double r) { return lattice_sphere(l, 1.0, r).size(); };
  EXPECT_EQ(count(Lattice::Hcp, 1.0), 13u);
  EXPECT_EQ(count(Lattice::Hcp, std::sqrt(2.0)), 19u);
  EXPECT_EQ(count(Lattice::Hcp, std::sqrt(8.0 / 3.0)), 21u);
  EXPECT_EQ(count(Lattice::Hcp, std::sqrt(3.0)), 39u);
  EXPECT_EQ(count(Lattice::Hcp, std::sqrt(11.0 / 3.0)), 51u);
  EXPECT_EQ(count(Lattice::Hcp, 2.0), 57u);
  EXPECT_EQ(count(Lattice::Hcp, 1.99), 51u);
  EXPECT_EQ(count(Lattice::Fcc, 1.0), 13u);
  EXPECT_EQ(count(Lattice::Fcc, std::sqrt(2.0)), 19u);
  EXPECT_EQ(count(Lattice::Fcc, std::sqrt(3.0)), 43u);
  EXPECT_EQ(count(Lattice::Fcc, 2.0), 55u);
  EXPECT_EQ(count(Lattice::Fcc, std::sqrt(5.0)), 79u);
  EXPECT_EQ(count(Lattice::SimpleCubic, 2.0), 33u);
  EXPECT_EQ(count(Lattice::SimpleCubic, std::sqrt(5.0)), 57u);
}

TEST(GrainLattice, Hcp57HasTheDerivedBondsCoordinationAndExtent) {
  const auto g = build_grain(spec(Lattice::Hcp, 2.0), 1);
  ASSERT_EQ(g.n_balls(), 57u);
  EXPECT_EQ(g.bonds.size(), 228u);
  EXPECT_DOUBLE_EQ(2.0 * double(g.bonds.size()) / double(g.n_balls()), 8.0);
  // The central ball touches 12 (close packing); no ball has more.
  const auto k = bonds_per_ball(g);
  EXPECT_EQ(k[0], 12);
  EXPECT_EQ(*std::max_element(k.begin(), k.end()), 12);
  EXPECT_NEAR(g.bounding_diameter, 5.0 * d, 1e-12 * d);
  // Lattice frame: x along a1 reaches +-2d; y reaches +-sqrt3 d; z (c axis) reaches
  // +-2 sqrt(2/3) d (the sites straight above and below the centre, one c = 1.633 d away).
  EXPECT_NEAR(extent(g, 0), 5.0 * d, 1e-12 * d);
  EXPECT_NEAR(extent(g, 1), (2.0 * std::sqrt(3.0) + 1.0) * d, 1e-12 * d);
  EXPECT_NEAR(extent(g, 2), (4.0 * std::sqrt(2.0 / 3.0) + 1.0) * d, 1e-12 * d);
  // Solid fraction inside the bounding sphere: 57 (d/D)^3 = 57 / 125 = 0.456.
  EXPECT_NEAR(57.0 * std::pow(d / g.bounding_diameter, 3), 0.456, 1e-12);
  // The centre is the central ball.
  EXPECT_NEAR(norm(g.centres[0]), 0.0, 1e-15 * d);
}

TEST(GrainLattice, SimpleCubic57HasOnly108Bonds) {
  const auto g = build_grain(spec(Lattice::SimpleCubic, std::sqrt(5.0)), 1);
  ASSERT_EQ(g.n_balls(), 57u);
  EXPECT_EQ(g.bonds.size(), 108u);
  // The 24 sites of the (2,1,0) shell each touch only two others (docs/grains.md, SC-57).
  const auto k = bonds_per_ball(g);
  EXPECT_EQ(std::count(k.begin(), k.end(), 2), 24);
  EXPECT_EQ(k[0], 6);
  EXPECT_NEAR(g.bounding_diameter, (2.0 * std::sqrt(5.0) + 1.0) * d, 1e-12 * d);
}

TEST(GrainLattice, BondsJoinExactlyTheTouchingPairsAndNoBallsOverlap) {
  for (auto l : {Lattice::Hcp, Lattice::SimpleCubic, Lattice::Fcc}) {
    const auto g = build_grain(spec(l, 2.3, Orientation::Random, 0.2), 11);
    std::set<std::pair<int, int>> bonded;
    for (const auto& b : g.bonds) {
      EXPECT_LT(b[0], b[1]);
      bonded.insert({b[0], b[1]});
    }
    EXPECT_EQ(bonded.size(), g.bonds.size()) << "no duplicate bonds";
    const int n = static_cast<int>(g.n_balls());
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const double r = norm(g.centres[i] - g.centres[j]);
        EXPECT_GT(r, d * (1 - 1e-12)) << lattice_name(l) << " overlap " << i << " " << j;
        const bool touching = std::abs(r - d) < 1e-9 * d;
        EXPECT_EQ(touching, bonded.count({i, j}) == 1) << lattice_name(l) << " " << i << " " << j;
      }
  }
}

TEST(GrainOrientation, RotationIsProperAndPreservesEveryDistance) {
  const auto fixed = build_grain(spec(Lattice::Hcp, 2.0), 5);
  const auto rot = build_grain(spec(Lattice::Hcp, 2.0, Orientation::Random), 5);
  const Eigen::Matrix3d& R = rot.rotation;
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_GT((R - Eigen::Matrix3d::Identity()).norm(), 1e-3);
  ASSERT_EQ(fixed.n_balls(), rot.n_balls());
  for (const auto& b : rot.bonds)
    EXPECT_NEAR(norm(rot.centres[b[0]] - rot.centres[b[1]]), d, 1e-13 * d);
  for (std::size_t i = 0; i < rot.n_balls(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_NEAR(norm(rot.centres[i] - rot.centres[j]), norm(fixed.centres[i] - fixed.centres[j]),
                  1e-13 * d);
  EXPECT_NEAR(rot.bounding_diameter, 5.0 * d, 1e-12 * d);
}

TEST(GrainOrientation, RandomRotationsAreUniform) {
  // Haar measure on SO(3): E[R_ij] = 0 and E[R_ij^2] = 1/3 for every entry. Over G draws the
  // standard error of a mean entry is sqrt(1/3 / G) and of a mean square sqrt(4/45 / G)
  // (Var R_ij^2 = E R^4 - 1/9 = 1/5 - 1/9); accept 4.5 standard errors.
  const int G = 4000;
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero(), sq = Eigen::Matrix3d::Zero();
  for (int s = 0; s < G; ++s) {
    const auto R = Rng(std::uint64_t(s), GrainStream::Orientation).rotation();
    mean += R;
    sq += R.cwiseProduct(R);
  }
  mean /= G;
  sq /= G;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(mean(i, j), 0.0, 4.5 * std::sqrt(1.0 / 3.0 / G));
      EXPECT_NEAR(sq(i, j), 1.0 / 3.0, 4.5 * std::sqrt(4.0 / 45.0 / G));
    }
}

TEST(GrainOrientation, AxialTurnsAboutZOnly) {
  const auto fixed = build_grain(spec(Lattice::Hcp, 2.0), 9);
  const auto ax = build_grain(spec(Lattice::Hcp, 2.0, Orientation::Axial), 9);
  for (std::size_t i = 0; i < ax.n_balls(); ++i)
    EXPECT_NEAR(ax.centres[i].z, fixed.centres[i].z, 1e-15);
  EXPECT_NEAR(ax.rotation(2, 2), 1.0, 1e-15);
}

TEST(GrainOmission, RemovesTheRoundedCountKeepsOnePieceAndRecentres) {
  const auto g = build_grain(spec(Lattice::Hcp, 2.0, Orientation::Random, 0.1), 21);
  EXPECT_EQ(g.n_sites, 57);
  EXPECT_EQ(g.n_balls(), 57u - 6u); // round(5.7)
  const auto piece = connected_pieces(g.n_balls(), g.bonds, {});
  EXPECT_TRUE(std::all_of(piece.begin(), piece.end(), [](int p) { return p == 0; }));
  Vec3 c{};
  double r_max = 0;
  for (const auto& x : g.centres) {
    c += x;
    r_max = std::max(r_max, norm(x));
  }
  EXPECT_NEAR(norm(c), 0.0, 1e-12 * d) << "centred on the centroid";
  EXPECT_DOUBLE_EQ(g.bounding_diameter, 2 * (r_max + g.radius));
  EXPECT_TRUE(std::is_sorted(g.site.begin(), g.site.end()));
  // Bonds are exactly the full grain's bonds between kept sites.
  const auto full = build_grain(spec(Lattice::Hcp, 2.0), 21);
  std::set<std::pair<int, int>> kept;
  for (const auto& b : full.bonds) {
    const auto i = std::find(g.site.begin(), g.site.end(), b[0]);
    const auto j = std::find(g.site.begin(), g.site.end(), b[1]);
    if (i != g.site.end() && j != g.site.end())
      kept.insert({int(i - g.site.begin()), int(j - g.site.begin())});
  }
  EXPECT_EQ(kept.size(), g.bonds.size());
}

TEST(GrainOmission, ASplitGrainIsRedrawn) {
  // SC with cutoff d: a centre and six arms. Leaving 2 of 7 balls is one piece only if the
  // centre stays (probability 6/21 per draw): every accepted grain must hold it.
  for (std::uint64_t s = 0; s < 50; ++s) {
    const auto g = build_grain(spec(Lattice::SimpleCubic, 1.0, Orientation::Fixed, 5.0 / 7.0), s);
    ASSERT_EQ(g.n_balls(), 2u);
    EXPECT_EQ(g.site[0], 0);
    EXPECT_EQ(g.bonds.size(), 1u);
  }
}

TEST(GrainPieces, LabelsFragmentsInOrderOfTheirFirstBall) {
  // 0-1-2 chain, 3-4 pair, 5 alone; killing bond 1-2 splits the chain.
  const std::vector<Bond> bonds = {{0, 1}, {1, 2}, {3, 4}};
  EXPECT_EQ(connected_pieces(6, bonds, {}), (std::vector<std::int32_t>{0, 0, 0, 1, 1, 2}));
  EXPECT_EQ(connected_pieces(6, bonds, {1, 0, 1}), (std::vector<std::int32_t>{0, 0, 1, 2, 2, 3}));
  // Bond order does not matter.
  const std::vector<Bond> rev = {{3, 4}, {1, 2}, {0, 1}};
  EXPECT_EQ(connected_pieces(6, rev, {}), (std::vector<std::int32_t>{0, 0, 0, 1, 1, 2}));
}

TEST(GrainDeterminism, SameSeedSameGrainOtherSeedOtherGrain) {
  const auto s = spec(Lattice::Hcp, 2.0, Orientation::Random, 0.1);
  const auto a = build_grain(s, 77), b = build_grain(s, 77), c = build_grain(s, 78);
  ASSERT_EQ(a.n_balls(), b.n_balls());
  for (std::size_t i = 0; i < a.n_balls(); ++i)
    EXPECT_EQ(a.centres[i], b.centres[i]);
  EXPECT_EQ(a.bonds, b.bonds);
  EXPECT_EQ(a.site, b.site);
  EXPECT_NE(a.site, c.site);
  EXPECT_GT((a.rotation - c.rotation).norm(), 1e-3);
}

TEST(GrainRandom, StreamsArePinnedAcrossPlatforms) {
  // The engine is std::mt19937_64, whose 10000th output for the default seed 5489 the C++
  // standard fixes ([rand.predef]): 9981545732273789042. Our uniform is its top 53 bits.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
  Rng r(5489);
  for (int i = 0; i < 9999; ++i)
    (void)r.bits();
  EXPECT_EQ(r.uniform(), double(9981545732273789042ULL >> 11) * 0x1.0p-53);
  // index() is exactly uniform: counts of 0..2 over many draws within 4.5 binomial sd.
  Rng q(1);
  int n[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i)
    ++n[q.index(3)];
  for (int k : n)
    EXPECT_NEAR(k, 10000, 4.5 * std::sqrt(30000 * (1.0 / 3) * (2.0 / 3)));
}
