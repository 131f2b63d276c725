// PFC local damping (Cundall 1987; System::finish_pass) against closed forms, on the branches
// the free fall of test_energy.cpp does not reach: a force against the motion (F v < 0, the
// damped force grows to |F| (1 + alpha)) and the torque part (a spin against its torque).
#include "clastic/dem/engine/system.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::dem;

TEST(LocalDamping, AForceAgainstTheMotionGrowsByAlpha) {
  // A free ball thrown upwards: gravity opposes its velocity, so each step the damping adds
  // alpha m g to the weight: it decelerates at g (1 + alpha) until it stops (t = 0.060 s here;
  // the run ends at 0.03 s, v_z still > 0). Velocity Verlet is exact for a constant
  // acceleration, so velocity and height are the closed forms to rounding.
  const double g = 9.81, alpha = 0.7, v0 = 1.0, dt = 1e-5;
  System s;
  s.balls.add(0, {0, 0, 0}, 1e-3, 2500, {0, 0, v0});
  s.set_contact_law({2000, 0, 0, 0, 0});
  s.set_time_step(dt);
  s.set_skin(0.1e-3);
  s.set_gravity({0, 0, -g});
  s.set_local_damping(alpha);
  s.set_energy_tracking(true);
  s.init();
  const int n = 3000;
  s.run(n);
  const double t = n * dt, a = g * (1 + alpha);
  ASSERT_GT(s.balls.v[0].z, 0.0); // still rising: the sign of F v never changed
  EXPECT_NEAR(s.balls.v[0].z, v0 - a * t, 1e-12);
  EXPECT_NEAR(s.balls.x[0].z, v0 * t - 0.5 * a * t * t, 1e-12);
  // The ledger: alpha m g |v| dt a step, i.e. alpha times the (negative) work of gravity.
  const auto& led = s.energy();
  EXPECT_LT(led.body_work, 0.0);
  EXPECT_NEAR(led.local_damping / -led.body_work, alpha, 1e-12);
}

TEST(LocalDamping, ASpinAgainstItsTorqueSlowsByOnePlusAlpha) {
  // A ball spinning about y (w0) at rest on a frictional floor, at its equilibrium overlap
  // m g / kn: the floor's friction slides at its Coulomb limit mu m g from the first force
  // pass on. It pushes the ball along +x (with the motion: F v > 0, the force shrinks to
  // (1 - alpha) mu m g) and its torque r mu m g opposes the spin (T w < 0: it grows to
  // (1 + alpha) r mu m g, I = 2/5 m r^2). While it slides (until v_x = r w_y, at 5.2 ms):
  //   w_y(t) = w0 - (1 + alpha) (5/2) mu g t / r,
  //   v_x(t) = (1 - alpha) mu g t + alpha mu g dt / 2,
  // the last term from the first half kick, taken with the force of init(), when v_x = 0 and
  // the damping of x had no sign.
  const double g = 9.81, alpha = 0.3, mu = 0.5, r = 1e-3, w0 = 100, dt = 1e-6, kn = 1e3;
  System s;
  s.balls.add(0, {0, 0, 0}, r, 2500);
  const double m = s.balls.m[0];
  s.balls.x[0] = {0, 0, r - m * g / kn};
  s.balls.w[0] = {0, w0, 0};
  s.set_contact_law({kn, 0, 0, 0, 0});
  Wall floor;
  floor.point = {0, 0, 0};
  floor.normal = {0, 0, 1};
  floor.kn = kn;
  floor.ks = kn;
  floor.friction = mu;
  s.walls.push_back(floor);
  s.set_time_step(dt);
  s.set_skin(0.1e-3);
  s.set_gravity({0, 0, -g});
  s.set_local_damping(alpha);
  s.init();
  const int n = 2000;
  s.run(n);
  const double t = n * dt;
  const Vec3 v = s.balls.v[0], w = s.balls.w[0];
  ASSERT_LT(v.x, r * w.y); // still sliding
  EXPECT_NEAR(w.y, w0 - (1 + alpha) * 2.5 * mu * g * t / r, 1e-9);
  EXPECT_NEAR(v.x, (1 - alpha) * mu * g * t + alpha * mu * g * dt / 2, 1e-12);
  EXPECT_EQ(w.x, 0.0);
  EXPECT_EQ(w.z, 0.0);
}
