// The background viscous drag (System::set_drag): a ball in flight, which neither a contact nor
// the local damping slows, loses velocity and spin as exp(-c t). Velocity Verlet with the drag
// taken at the half-step velocities (as the local damping is) gives the discrete closed form
//   v_N = v_0 (1 - c dt / 2)^2 (1 - c dt)^(N - 1)
// (init's force -m c v_0; every later force from v_(n+1/2), which the step multiplies by
// 1 - c dt), so the run is checked against it to rounding and against exp(-c t) to O(c dt).
#include "clastic/core/error.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/engine/system.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace clastic;
using namespace clastic::dem;

TEST(Drag, AFreeBallSlowsAsExpMinusRateTimeInVelocityAndSpin) {
  const double c = 1e3, dt = 1e-6;
  const int n = 2000; // c t = 2
  const Vec3 v0{1.0, -2.0, 0.5}, w0{100, 0, -50};
  System s;
  s.balls.add(0, {0, 0, 0}, 1e-3, 2500, v0);
  s.balls.w[0] = w0;
  s.set_contact_law({2000, 0, 0, 0, 0});
  s.set_time_step(dt);
  s.set_skin(0.1e-3);
  s.set_drag(c);
  s.set_energy_tracking(true);
  s.init();
  const double ke0 = measure(s).kinetic_energy;
  s.run(n);
  const double discrete = std::pow(1 - 0.5 * c * dt, 2) * std::pow(1 - c * dt, n - 1);
  const double exact = std::exp(-c * n * dt);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(s.balls.v[0][a], v0[a] * discrete, 1e-13 * std::abs(v0[a]));
    EXPECT_NEAR(s.balls.w[0][a], w0[a] * discrete, 1e-13 * std::abs(w0[a]));
    // O(c dt) from the exponential: c dt = 1e-3 over c t = 2 gives a relative 1e-3.
    EXPECT_NEAR(s.balls.v[0][a], v0[a] * exact, 1.5e-3 * std::abs(v0[a] * exact));
  }
  // The ledger holds what the drag took: initial = final + dissipated, to the ledger's O(c dt).
  const double ke = measure(s).kinetic_energy;
  EXPECT_NEAR(ke, ke0 * exact * exact, 3e-3 * ke0 * exact * exact);
  EXPECT_NEAR((ke + s.energy().viscous) / ke0, 1.0, 2e-3);
  EXPECT_GT(s.energy().viscous, 0.9 * ke0);
}

TEST(Drag, ANegativeOrNonFiniteRateIsRefused) {
  System s;
  EXPECT_THROW(s.set_drag(-1), NumericalError);
  EXPECT_THROW(s.set_drag(std::numeric_limits<double>::quiet_NaN()), NumericalError);
  EXPECT_THROW(s.set_drag(std::numeric_limits<double>::infinity()), NumericalError);
  s.set_drag(0);
  EXPECT_EQ(s.drag(), 0.0);
}
