// The Love-Weber stress of measure() includes the bonds (bonded pairs are not in the contact
// list): for one bond in a periodic cell, sigma = F_n |d| n (x) n / V exactly (F_n = kn (d0 -
// |d|), negative in tension; Love 1927, compression positive), also across the periodic
// boundary; a bond broken in tension carries nothing.
#include "clastic/dem/engine/measures.hpp"

#include "dem_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::dem;

namespace {

constexpr double kL = 10e-3, kR = 0.5e-3, kKn = 5000;
// Bond 2 % longer than its reference length: not touching (no contact), tension 0.1 N.
constexpr double kDist = 1.02e-3, kD0 = 1.0e-3;

// Ball 0 near the lower x face, ball 1 across the periodic boundary along n = (0.6, 0.8, 0).
System stretched_bond(double tensile) {
  System s;
  s.box = clastic::dem::testing::periodic_cube(kL);
  const Vec3 x0{0.3e-3, 5e-3, 5e-3};
  const Vec3 n{0.6, 0.8, 0};
  Vec3 x1 = x0 - kDist * n;
  x1.x += kL; // wrapped into the cell: the bond spans the x boundary
  s.balls.add(1, x0, kR, 2500);
  s.balls.add(2, x1, kR, 2500);
  s.set_contact_law({2000, 500, 0, 0, 0.5});
  s.bonds.add(0, 1, kD0, kKn, kKn, tensile, 1.0);
  s.set_time_step(1e-7);
  s.set_skin(0.1e-3);
  s.init();
  return s;
}

} // namespace

TEST(MeasureBonds, StressOfOneBondAcrossThePeriodicBoundary) {
  const System s = stretched_bond(1.0);
  const Measures m = measure(s);
  const double fn = kKn * (kD0 - kDist); // -0.1 N: tension
  const double v = kL * kL * kL;
  const double n[3] = {0.6, 0.8, 0.0};
  // Voigt xx yy zz yz xz xy.
  const int a[6] = {0, 1, 2, 1, 0, 0}, b[6] = {0, 1, 2, 2, 2, 1};
  for (int c = 0; c < 6; ++c) {
    const double expect = fn * kDist * n[a[c]] * n[b[c]] / v;
    // Round-off only: a few ulps of the 0.1 N force times 1 mm.
    EXPECT_NEAR(m.stress[c], expect, 1e-12 * std::abs(fn * kDist / v)) << "component " << c;
  }
  EXPECT_NEAR(m.pressure, fn * kDist / (3 * v), 1e-12 * std::abs(fn * kDist / v));
  EXPECT_LT(m.pressure, 0.0); // tension is negative, compression positive
  EXPECT_EQ(m.n_contacts, 0);
}

TEST(MeasureBonds, BrokenBondCarriesNoStress) {
  const System s = stretched_bond(0.05); // 0.1 N tension > 0.05 N strength: breaks at init
  ASSERT_EQ(s.break_events().size(), 1u);
  const Measures m = measure(s);
  for (int c = 0; c < 6; ++c)
    EXPECT_EQ(m.stress[c], 0.0) << "component " << c;
}
