// The periodic cell's stress servo and work ledger see bond forces (issue 3 items 4, 5).
//
// A jittered simple-cubic lattice joined by contact bonds only (no pair touches without a bond),
// servoed to an isotropic compressive target. Bond forces are the only forces, so a servo that
// sums contact forces alone measures zero stress and compresses at its rate cap for ever; the
// Love-Weber stress with the bonds (measure()) must reach the target, and the work the cell
// does must equal what the sample stores and dissipates.
#include "clastic/dem/engine/measures.hpp"

#include "dem_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::dem;

namespace {

constexpr int kN = 5;         // 5^3 balls
constexpr double kA = 1.0e-3; // lattice spacing [m]
constexpr double kKn = 5000;  // bond stiffness, normal and shear [N/m]

// Bonds between lattice neighbours (the periodic ones included), reference length the
// initial nearest-image distance: the lattice starts stress-free and at rest.
System bonded_lattice() {
  System s;
  s.box = clastic::dem::testing::periodic_cube(kN * kA);
  s.balls = clastic::dem::testing::lattice_balls(kN, kA, 0.5 * kA, 0.05 * kA, 3, 0.0);
  auto site = [](int i, int j, int k) {
    return std::uint32_t(((k + kN) % kN * kN + (j + kN) % kN) * kN + (i + kN) % kN);
  };
  const Vec3 len = s.box.length();
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i) {
        const std::uint32_t a = site(i, j, k);
        for (const std::uint32_t b : {site(i + 1, j, k), site(i, j + 1, k), site(i, j, k + 1)}) {
          Vec3 d = s.balls.x[a] - s.balls.x[b];
          for (int c = 0; c < 3; ++c)
            d[c] -= len[c] * std::nearbyint(d[c] / len[c]);
          s.bonds.add(std::min(a, b), std::max(a, b), norm(d), kKn, kKn, 10.0, 10.0);
        }
      }
  s.set_contact_law({kKn, kKn, 0, 0, 0.5});
  s.set_local_damping(0.7);
  s.set_time_step(2e-6); // 0.2 of sqrt(m / (2 kn)) = 1.1e-5 s
  s.set_skin(0.05e-3);
  s.set_energy_tracking(true);
  return s;
}

} // namespace

TEST(EngineCellBonds, ServoReachesTheTargetOnTheStressThatIncludesBonds) {
  System s = bonded_lattice();
  // The affine prediction: with kn = ks a bond is an isotropic spring, F = kn u, so an affine
  // strain eps_a along axis a gives sigma_aa = kn eps_a sum_b d_ba^2 / V over the bonds b
  // (vectors d_b, nearest image): eps_a = sigma V / (kn sum_b d_ba^2).
  double sum_d2[3] = {0, 0, 0};
  {
    const Vec3 len = s.box.length();
    for (std::size_t b = 0; b < s.bonds.size(); ++b) {
      Vec3 d = s.balls.x[s.bonds.i[b]] - s.balls.x[s.bonds.j[b]];
      for (int c = 0; c < 3; ++c) {
        d[c] -= len[c] * std::nearbyint(d[c] / len[c]);
        sum_d2[c] += d[c] * d[c];
      }
    }
  }
  const double volume0 = std::pow(kN * kA, 3);
  // 20 kPa: an edge strain of sigma a / kn = 4e-3 in the bonds (0.02 N each, far below their
  // 10 N strength). Rate cap 1/s: at least 2000 steps of compression.
  const double target = 20e3;
  for (int ax = 0; ax < 3; ++ax)
    s.set_cell_stress_control(ax, target, 1.0);
  s.init();
  s.run(10000); // settled after 2000 steps
  const Measures m = measure(s);
  EXPECT_EQ(m.n_contacts, 0); // the bonds carry everything
  EXPECT_EQ(s.bonds.n_intact(), s.bonds.size());
  // At rest the servo holds the target to round-off: measured 9e-15 on each axis (the bound
  // was 1 %).
  for (int ax = 0; ax < 3; ++ax)
    EXPECT_NEAR(m.stress[ax] / target, 1.0, 1e-12) << "axis " << ax;
  // The strain it took. For a perfect simple cubic lattice of bonds sigma = kn eps / a; the
  // jitter (0.05 a) adds to sum_b d_ba^2, and the affine prediction above takes it in: measured
  // (2026-12-20) eps / (sigma a / kn) = 0.9945 on each axis, eps / eps_affine = 0.9985, 0.9999,
  // 0.9998. The rest is the balls' non-affine relaxation in the jittered lattice and the finite
  // strain (second order: eps / 2 = 2e-3): 3e-3 bounds it; the perfect lattice's form to 1 %.
  for (int ax = 0; ax < 3; ++ax) {
    const double eps = 1.0 - s.box.length()[ax] / (kN * kA);
    const double eps_affine = target * volume0 / (kKn * sum_d2[ax]);
    EXPECT_NEAR(eps / eps_affine, 1.0, 3e-3) << "axis " << ax;
    EXPECT_NEAR(eps / (target * kA / kKn), 1.0, 1e-2) << "axis " << ax;
  }

  // Work ledger: the cell's work is the bonds' strain energy, the kinetic energy and the local
  // damping (the balls start at rest; the jitter makes them move a little). The ledger takes the
  // stress of each step's force pass times that step's strain increment (a left Riemann sum of
  // sigma dV): with the strain reached in no fewer than 2000 steps its error is below 1/2000 of the
  // work, so the balance must hold to 1e-3.
  const EnergyLedger& led = s.energy();
  ASSERT_GT(led.boundary_work, 0.0);
  const double stored = m.bond_energy + m.kinetic_energy + led.local_damping;
  EXPECT_NEAR(stored / led.boundary_work, 1.0, 1e-3)
      << "bond " << m.bond_energy << " KE " << m.kinetic_energy << " damping " << led.local_damping
      << " work " << led.boundary_work;
}
