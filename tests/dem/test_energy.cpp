// Energy balance of the integrator and the dissipative effects.
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/engine/system.hpp"

#include "dem_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::dem;
using clastic::dem::testing::lattice_balls;
using clastic::dem::testing::periodic_cube;

TEST(Energy, ConservedWithoutDampingOrFriction) {
  // 125 balls, a gas of elastic collisions in a periodic box; kinetic plus spring energy must
  // stay constant. Velocity Verlet conserves a shadow energy: the error oscillates with
  // amplitude ~ (omega dt)^2 / 8 of the contact energy (omega dt = 0.0055 here, ~4e-6) and
  // does not drift; 1e-4 of the total over 1e5 steps (the brief's criterion) has a margin.
  System s;
  s.box = periodic_cube(5 * 1.1e-3);
  s.balls = lattice_balls(5, 1.1e-3, 0.5e-3, 0.04e-3, 3, 0.2);
  s.set_contact_law({2000, 0, 0, 0, 0});
  s.set_time_step(1e-7);
  s.set_skin(0.05e-3);
  s.init();
  auto total = [&] {
    const auto m = measure(s);
    return m.kinetic_energy + m.strain_energy;
  };
  const double e0 = total();
  double worst = 0;
  long collisions_seen = 0;
  for (int k = 0; k < 100; ++k) {
    s.run(1000);
    worst = std::max(worst, std::abs(total() - e0) / e0);
    collisions_seen += measure(s).n_contacts;
  }
  EXPECT_GT(collisions_seen, 50); // the balls do collide
  EXPECT_LT(worst, 1e-4);
}

TEST(Energy, FrictionAndDashpotsAccountForTheLostEnergy) {
  // With viscous dashpots and Coulomb friction on, kinetic + strain energy + dissipated energy
  // is conserved up to the integrator's error. The ledgers are first-order accurate (they use
  // the half-step velocities), so a bound of 1e-3 of the initial energy is stated.
  System s;
  s.box = periodic_cube(5 * 1.05e-3);
  s.balls = lattice_balls(5, 1.05e-3, 0.5e-3, 0.03e-3, 5, 0.3);
  s.set_contact_law({2000, 2000.0 * 2 / 7, 3000, 1500, 0.3});
  s.set_time_step(1e-7);
  s.set_skin(0.05e-3);
  s.set_energy_tracking(true);
  s.init();
  const auto m0 = measure(s);
  const double e0 = m0.kinetic_energy + m0.strain_energy;
  s.run(60000);
  const auto m = measure(s);
  const auto& led = s.energy();
  EXPECT_GT(led.friction, 0.01 * e0);
  EXPECT_GT(led.viscous, 0.01 * e0);
  const double balance = m.kinetic_energy + m.strain_energy + led.friction + led.viscous;
  EXPECT_NEAR(balance / e0, 1.0, 1e-3);
}

TEST(Energy, LocalDampingDissipatesWhatItsFormulaSays) {
  // A single free ball under gravity with local damping alpha: the damped force is
  // F (1 - alpha sgn(F v)) = m g (1 - alpha) while it falls, so it falls with acceleration
  // g (1 - alpha), and the ledger holds alpha m g |v| dt summed, i.e. alpha times the work
  // of gravity.
  System s;
  s.balls.add(0, {0, 0, 0}, 1e-3, 2500, {0, 0, -1e-3});
  s.set_contact_law({2000, 0, 0, 0, 0});
  s.set_time_step(1e-5);
  s.set_skin(0.1e-3);
  s.set_gravity({0, 0, -9.81});
  s.set_local_damping(0.7);
  s.set_energy_tracking(true);
  s.init();
  const int n = 10000;
  s.run(n);
  const double t = n * 1e-5;
  EXPECT_NEAR(s.balls.v[0].z, -1e-3 - 9.81 * 0.3 * t, 1e-12);
  const auto& led = s.energy();
  EXPECT_NEAR(led.local_damping / led.body_work, 0.7, 1e-9);
  const double ke = 0.5 * s.balls.m[0] * (s.balls.v[0].z * s.balls.v[0].z - 1e-6);
  EXPECT_NEAR((ke + led.local_damping) / led.body_work, 1.0, 1e-3);
}
