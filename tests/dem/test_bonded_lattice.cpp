// The bonded-lattice scene of `clastic bench dem-bonded`: the expected numbers of balls and
// bonds (57 and 228 per HCP grain, docs/grains.md section 1), bonds only between touching balls
// of one grain, no overlap between grains, flaw-scheme strengths per grain, a scene at rest
// that stays at rest with every bond intact, and a compression that breaks bonds where grains
// are loaded (flawed bonds first).
#include "clastic/core/error.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/samples/bonded_lattice.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::dem;

namespace {

// Minimum-image separation in the periodic box.
Vec3 min_image(const System& s, std::size_t a, std::size_t b) {
  Vec3 d = s.balls.x[a] - s.balls.x[b];
  const Vec3 l = s.box.length();
  for (int k = 0; k < 3; ++k)
    d[k] -= l[k] * std::nearbyint(d[k] / l[k]);
  return d;
}

BondedLatticeSpec small_spec() {
  BondedLatticeSpec spec;
  spec.n_grains = {2, 2, 3};
  spec.seed = 11;
  return spec;
}

} // namespace

TEST(BondedLattice, BuildsFiftySevenBallsAndTwoHundredTwentyEightBondsPerGrain) {
  System s;
  const BondedLattice lat = build_bonded_lattice(small_spec(), s);
  EXPECT_EQ(lat.n_grains, 12u);
  EXPECT_EQ(lat.n_balls, 12u * 57u);
  EXPECT_EQ(lat.n_bonds, 12u * 228u);
  EXPECT_EQ(s.balls.size(), lat.n_balls);
  EXPECT_EQ(s.bonds.size(), lat.n_bonds);
  std::vector<int> balls_of(12, 0), bonds_of(12, 0);
  for (std::size_t b = 0; b < s.balls.size(); ++b) {
    ++balls_of[std::size_t(s.balls.grain[b])];
    EXPECT_EQ(s.balls.id[b], std::int64_t(b));
  }
  for (std::size_t k = 0; k < s.bonds.size(); ++k)
    ++bonds_of[std::size_t(s.bonds.grain[k])];
  for (int g = 0; g < 12; ++g) {
    EXPECT_EQ(balls_of[std::size_t(g)], 57) << "grain " << g;
    EXPECT_EQ(bonds_of[std::size_t(g)], 228) << "grain " << g;
  }
  // HCP-57 bounding diameter D = 5d (grain.hpp); lattice spacing = D; box = 2D x 2D x 3D.
  const double d = small_spec().grain.ball_diameter;
  EXPECT_NEAR(lat.grain_diameter, 5 * d, 1e-12 * d);
  EXPECT_NEAR(s.box.length().z, 3 * lat.spacing, 1e-15);
  EXPECT_TRUE(s.box.fully_periodic());
}

TEST(BondedLattice, BondsJoinTouchingBallsOfOneGrainOnly) {
  System s;
  (void)build_bonded_lattice(small_spec(), s);
  const double d = small_spec().grain.ball_diameter;
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    const auto i = s.bonds.i[k], j = s.bonds.j[k];
    EXPECT_LT(i, j);
    EXPECT_EQ(s.balls.grain[i], s.bonds.grain[k]);
    EXPECT_EQ(s.balls.grain[j], s.bonds.grain[k]);
    // Touching (centre distance d, up to rounding of the rotation) and at zero force.
    const double dist = norm(s.balls.x[i] - s.balls.x[j]);
    EXPECT_NEAR(dist, d, 1e-12 * d);
    EXPECT_EQ(s.bonds.d0[k], dist);
    EXPECT_TRUE(s.bonds.alive[k]);
  }
}

TEST(BondedLattice, GrainsDoNotOverlapEachOther) {
  System s;
  const BondedLattice lat = build_bonded_lattice(small_spec(), s);
  const std::size_t n = s.balls.size();
  double closest = 1e300; // smallest centre distance / (r_a + r_b) between different grains
  for (std::size_t a = 0; a < n; ++a) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(s.balls.x[a][k], s.box.lo[k]);
      EXPECT_LT(s.balls.x[a][k], s.box.hi[k]);
    }
    for (std::size_t b = a + 1; b < n; ++b) {
      if (s.balls.grain[a] == s.balls.grain[b]) continue;
      const double rs = s.balls.r[a] + s.balls.r[b];
      closest = std::min(closest, norm(min_image(s, a, b)) / rs);
    }
  }
  // Every ball lies inside its grain's bounding sphere and the spheres are D apart: distance
  // >= r_a + r_b, up to rounding (1e-12).
  EXPECT_GE(closest, 1.0 - 1e-12);
  (void)lat;
}

TEST(BondedLattice, StrengthsFollowTheFlawSchemeOfEachGrain) {
  System s;
  const BondedLatticeSpec spec = small_spec();
  const BondedLattice lat = build_bonded_lattice(spec, s);
  std::size_t flawed = 0;
  for (std::size_t g = 0; g < lat.n_grains; ++g) {
    const BondStrengths st = draw_bond_strengths(spec.strength, 228, population_seed(spec.seed, g));
    for (std::size_t k = 0; k < 228; ++k) {
      EXPECT_EQ(s.bonds.normal_strength[g * 228 + k], st.normal_strength[k]);
      EXPECT_EQ(s.bonds.shear_strength[g * 228 + k], st.shear_strength[k]);
      flawed += st.flawed[k];
    }
  }
  EXPECT_EQ(lat.n_flawed, flawed);
  // Grain g does not depend on the lattice around it (its own seed): the same relative ball
  // positions in a 1 x 1 x 1 and the 2 x 2 x 3 lattice.
  System one;
  BondedLatticeSpec spec1 = spec;
  spec1.n_grains = {1, 1, 1};
  (void)build_bonded_lattice(spec1, one);
  const Vec3 shift = s.balls.x[0] - one.balls.x[0];
  for (std::size_t b = 0; b < 57; ++b)
    EXPECT_NEAR(norm(s.balls.x[b] - one.balls.x[b] - shift), 0.0, 1e-15);
}

TEST(BondedLattice, SceneAtRestStaysAtRestWithEveryBondIntact) {
  System s;
  (void)build_bonded_lattice(small_spec(), s);
  s.init();
  s.run(200);
  EXPECT_EQ(s.bonds.n_intact(), s.bonds.size());
  EXPECT_TRUE(s.break_events().empty());
  double vmax = 0;
  for (std::size_t b = 0; b < s.balls.size(); ++b)
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(std::isfinite(s.balls.x[b][k]));
      ASSERT_TRUE(std::isfinite(s.balls.w[b][k]));
      vmax = std::max(vmax, std::abs(s.balls.v[b][k]));
    }
  // The only forces are bond forces from rounding: |d0 - |d|| <= ~1e-20 m, times 4e6 N/m
  // gives ~1e-13 N on 1.4e-9 kg, i.e. ~1e-4 m/s^2 over 200 x 2.7e-9 s: ~1e-10 m/s at most.
  EXPECT_LT(vmax, 1e-9);
}

// The benchmark's strain rate (7 % over 600 steps) on grains that do not touch yet (1.75 %
// strain: gaps between grains close only past about 2 %), with the table's weak bonds (0.5 N,
// flawed 0.025 N): started rigid, the grains carry no load and keep every bond; started at
// rest, the affine remap squeezes each grain and the impulse breaks flawed bonds.
TEST(BondedLattice, RigidStartSendsNoImpulseThroughTheBonds) {
  for (const bool rigid : {true, false}) {
    System s;
    BondedLatticeSpec spec = small_spec();
    spec.strength.normal_strength = spec.strength.shear_strength = 0.5;
    const BondedLattice lat = build_bonded_lattice(spec, s);
    const Vec3 vbox = (-0.07 / (600 * lat.dt)) * s.box.length();
    if (rigid)
      start_rigid_grains(s, vbox);
    else
      s.set_box_velocity(vbox);
    s.init();
    double fmax = 0;
    for (int k = 0; k < 150; ++k) {
      s.step();
      for (const auto& bf : s.bond_forces())
        fmax = std::max(fmax, norm(bf.f));
    }
    std::size_t touching = 0; // contacts between grains
    for (std::size_t q = 0; q < s.pairs().size(); ++q) {
      const Vec3 d = s.pair_separation(q);
      const double rs = s.balls.r[s.pairs().i[q]] + s.balls.r[s.pairs().j[q]];
      const bool between = s.balls.grain[s.pairs().i[q]] != s.balls.grain[s.pairs().j[q]];
      touching += between && dot(d, d) < rs * rs ? 1 : 0;
    }
    ASSERT_EQ(touching, 0u) << "grains touch: the test no longer isolates the start";
    if (rigid) {
      EXPECT_EQ(s.bonds.n_intact(), s.bonds.size());
      // Without the one-step-back shift every bond would carry kn |L'/L| dt d = 0.047 N of
      // spurious tension, without the velocities an impulse of up to 0.58 N (measured); what
      // remains is init()'s force pass on the shifted shape and the change of L'/L as the cell
      // shrinks (measured 0.0046 N): a quarter of the weakest bond at most.
      EXPECT_LT(fmax, 0.25 * 0.025);
    } else {
      EXPECT_LT(s.bonds.n_intact(), s.bonds.size());
    }
  }
}

TEST(BondedLattice, CompressionBreaksBondsWhereGrainsAreLoaded) {
  System s;
  BondedLatticeSpec spec = small_spec();
  spec.n_grains = {2, 2, 2};
  spec.strength.normal_strength = spec.strength.shear_strength = 5.0; // the benchmark's value
  const BondedLattice lat = build_bonded_lattice(spec, s);
  const long steps = 900;
  start_rigid_grains(s, (-0.07 / (double(steps) * lat.dt)) * s.box.length());
  s.init();
  s.run(steps);
  const auto& ev = s.break_events();
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.size(), s.bonds.size() - s.bonds.n_intact());
  std::size_t flawed_broken = 0;
  for (const auto& e : ev) {
    EXPECT_EQ(s.balls.grain[std::size_t(e.ball_i)], e.grain); // ids are indices here
    EXPECT_EQ(s.balls.grain[std::size_t(e.ball_j)], e.grain);
  }
  for (std::size_t k = 0; k < s.bonds.size(); ++k)
    if (!s.bonds.alive[k] && s.bonds.normal_strength[k] < spec.strength.normal_strength)
      ++flawed_broken;
  // Flawed bonds are 20 times weaker: they make up far more of the broken bonds than of all
  // bonds (30 % on average).
  const double flawed_share_all = double(lat.n_flawed) / double(lat.n_bonds);
  EXPECT_GT(double(flawed_broken) / double(ev.size()), 1.5 * flawed_share_all);
  for (std::size_t b = 0; b < s.balls.size(); ++b)
    for (int k = 0; k < 3; ++k)
      ASSERT_TRUE(std::isfinite(s.balls.v[b][k]));
}

TEST(BondedLattice, GridForTargetSizesAndBadSpecs) {
  EXPECT_EQ(lattice_for_balls(5000, 57), (std::array<int, 3>{4, 4, 5}));
  EXPECT_EQ(lattice_for_balls(20000, 57), (std::array<int, 3>{7, 7, 7}));
  EXPECT_EQ(lattice_for_balls(80000, 57), (std::array<int, 3>{10, 12, 12}));
  EXPECT_EQ(lattice_for_balls(10, 57), (std::array<int, 3>{1, 1, 1}));
  System s;
  BondedLatticeSpec spec;
  spec.spacing_ratio = 0.9;
  EXPECT_THROW(build_bonded_lattice(spec, s), clastic::NumericalError);
  spec = {};
  spec.n_grains = {2, 0, 2};
  EXPECT_THROW(build_bonded_lattice(spec, s), clastic::NumericalError);
  // Critical step: sqrt(0.4 m / (12 k)), the rotational estimate (bonded_lattice.hpp).
  EXPECT_DOUBLE_EQ(bonded_lattice_critical_dt(3.0, 0.1), std::sqrt(1.0));
}
