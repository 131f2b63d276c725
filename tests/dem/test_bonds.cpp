// PFC contact bonds against their definition: a bonded pair pulled apart breaks at its tensile
// strength; sheared under compression it breaks at its shear strength and then slides with
// Coulomb friction; a bonded pair feels the bond only (no contact force on top).
#include "clastic/dem/engine/system.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::dem;

namespace {

constexpr double kR = 0.5e-3;
constexpr double kHeavy = 1e15; // kg/m^3: the balls follow the imposed velocities

// Two heavy balls at centre distance `dist` along x, bonded with reference distance 2 kR.
System bonded_pair(double dist, double bond_kn, double bond_ks, double tensile, double shear) {
  System s;
  s.balls.add(10, {0, 0, 0}, kR, kHeavy);
  s.balls.add(11, {dist, 0, 0}, kR, kHeavy);
  s.set_contact_law({2000, 2000, 0, 0, 0.4});
  s.bonds.add(0, 1, 2 * kR, bond_kn, bond_ks, tensile, shear, 7);
  s.set_time_step(1e-6);
  s.set_skin(0.1e-3);
  return s;
}

// Impose velocities (heavy balls: the forces change them by ~1e-20 m/s per step).
void drive(System& s, Vec3 v0, Vec3 v1) {
  s.balls.v[0] = v0;
  s.balls.v[1] = v1;
}

} // namespace

TEST(Bonds, PulledApartBreaksAtItsTensileStrength) {
  const double kn = 5000, tensile = 0.02, u = 1e-3; // separation rate 2u
  System s = bonded_pair(2 * kR, kn, kn, tensile, 1.0);
  s.init();
  double last_tension = 0;
  for (int k = 0; k < 10000 && s.break_events().empty(); ++k) {
    drive(s, {-u, 0, 0}, {u, 0, 0});
    s.step();
    // Force on ball 0 (at -x): tension pulls it towards +x.
    if (s.break_events().empty()) last_tension = s.bond_forces()[0].f.x;
  }
  ASSERT_EQ(s.break_events().size(), 1u);
  const auto& ev = s.break_events()[0];
  EXPECT_EQ(ev.mode, BreakMode::Tensile);
  EXPECT_EQ(ev.ball_i, 10);
  EXPECT_EQ(ev.ball_j, 11);
  EXPECT_EQ(ev.grain, 7);
  // The tension grows by kn 2u dt = 1e-5 N a step: the break force lies within one increment
  // above the strength, the last intact force below it.
  const double inc = kn * 2 * u * 1e-6;
  EXPECT_GE(-ev.fn, tensile);
  EXPECT_LT(-ev.fn, tensile + inc * (1 + 1e-9));
  EXPECT_LT(last_tension, tensile);
  EXPECT_GT(last_tension, tensile - inc * (1 + 1e-9));
  EXPECT_NEAR(ev.position.x, kR, 1e-12); // middle of the gap (the balls move symmetrically)
  // Tensile break zeroes both forces; a separating pair has no contact afterwards.
  drive(s, {-u, 0, 0}, {u, 0, 0});
  s.step();
  EXPECT_EQ(s.balls.f[0], (Vec3{}));
  EXPECT_EQ(s.bonds.n_intact(), 0u);
}

TEST(Bonds, ShearedUnderCompressionBreaksAtItsShearStrengthThenSlides) {
  const double kn = 2000, delta = 5e-6, shear_strength = 0.004, u = 2e-3;
  // Compressed by delta: F_n = kn delta = 0.01 N; Coulomb limit mu F_n = 0.004 N... choose
  // the strength above it so that the drop to friction is visible: 0.004 < 0.006.
  System s = bonded_pair(2 * kR - delta, kn, kn, 1.0, 1.5 * shear_strength);
  s.init();
  double peak = 0;
  for (int k = 0; k < 20000 && s.break_events().empty(); ++k) {
    drive(s, {0, 0, 0}, {0, u, 0});
    s.step();
    peak = std::max(peak, std::abs(s.bond_forces()[0].f.y));
  }
  ASSERT_EQ(s.break_events().size(), 1u);
  const auto& ev = s.break_events()[0];
  EXPECT_EQ(ev.mode, BreakMode::Shear);
  const double inc = kn * u * 1e-6; // shear force increment per step
  EXPECT_GE(ev.fs, 1.5 * shear_strength);
  EXPECT_LT(ev.fs, 1.5 * shear_strength + inc * (1 + 1e-9));
  // Normal force at break: the slide of y rotates the pair and lengthens it to
  // hypot(d0 - delta, y) (a 1e-3 effect here), so compare with that geometry.
  const double y = s.balls.x[1].y - s.balls.x[0].y;
  EXPECT_NEAR(ev.fn, kn * (2 * kR - std::hypot(2 * kR - delta, y)), 1e-12);
  // Then a frictional contact: sliding at |F_t| = mu F_n (the normal overlap is unchanged to
  // first order by the tangential motion over these steps: 2e-6 m of slide at 1 mm distance
  // changes the distance by 2e-9 m, i.e. 4e-4 of delta).
  for (int k = 0; k < 1000; ++k) {
    drive(s, {0, 0, 0}, {0, u, 0});
    s.step();
  }
  ASSERT_EQ(s.pairs().size(), 1u);
  // Split the force on ball 0 into normal and tangential parts about the current normal.
  const Vec3 f0 = s.balls.f[0];
  const Vec3 d = s.balls.x[0] - s.balls.x[1];
  const Vec3 n = d * (1.0 / norm(d));
  const double fn = dot(f0, n);
  const Vec3 ft = f0 - fn * n;
  EXPECT_NEAR(norm(ft), 0.4 * fn, 1e-9 * fn);
  EXPECT_GT(ft.y, 0.0); // friction drags ball 0 along +y with ball 1
  EXPECT_NEAR(fn, kn * (2 * kR - norm(d)), 1e-12);
}

TEST(Bonds, BondedPairFeelsOnlyTheBond) {
  const double bond_kn = 7000, delta = 3e-6;
  System s = bonded_pair(2 * kR - delta, bond_kn, bond_kn, 1.0, 1.0);
  s.init();
  EXPECT_EQ(s.pairs().size(), 0u); // excluded from the contact list
  // Ball 0 sits at -x of ball 1: pushed towards -x by the bond alone, kn_bond delta.
  EXPECT_NEAR(s.balls.f[0].x, -bond_kn * delta, 1e-12);
  EXPECT_NEAR(s.balls.f[1].x, bond_kn * delta, 1e-12);
}
