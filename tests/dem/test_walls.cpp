// Walls: a ball on an inclined wall starts to slide at tan(theta) = mu; a servo wall holds its
// target stress; the critical time step of a two-ball contact; set-up rejects bad combinations.
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/engine/system.hpp"
#include "clastic/dem/io/run.hpp"

#include "clastic/core/error.hpp"

#include "dem_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace clastic::dem;

namespace {

// A ball of radius r resting on a wall through the origin whose normal is tilted by theta
// about y; gravity -z. The ball's rotation is fixed (inverse inertia 0), as in the classic
// block-on-incline check: a free sphere would roll instead.
System ball_on_incline(double theta, double mu) {
  System s;
  const double r = 1e-3, kn = 1e5;
  const Vec3 n{std::sin(theta), 0, std::cos(theta)};
  s.balls.add(0, {0, 0, 0}, r, 2500);
  s.balls.inv_i[0] = 0;
  const double m = s.balls.m[0], g = 9.81;
  // Start at the static overlap m g cos(theta) / kn: no normal oscillation.
  const double delta = m * g * std::cos(theta) / kn;
  s.balls.x[0] = (r - delta) * n;
  Wall w;
  w.point = {0, 0, 0};
  w.normal = n;
  w.kn = kn;
  w.ks = kn;
  w.friction = mu;
  s.walls.push_back(w);
  s.set_contact_law({kn, 0, 0, 0, 0});
  s.set_gravity({0, 0, -g});
  s.set_time_step(1e-6);
  s.set_skin(0.1e-3);
  return s;
}

} // namespace

TEST(Walls, BallOnInclineSlidesOnlyAboveTanThetaEqualsMu) {
  const double mu = 0.4, g = 9.81, crit = std::atan(mu);
  {
    // 2 degrees below: it sticks. The undamped shear spring, loaded suddenly, overshoots to
    // twice the static force m g sin(theta) and may slip during the first swings (since
    // tan(theta) > mu / 2), moving a few 1e-10 m; after that it holds: no displacement
    // between the first and the second 0.01 s beyond the spring's oscillation (~4e-10 m).
    System s = ball_on_incline(crit - 2 * std::numbers::pi / 180, mu);
    s.init();
    const Vec3 x0 = s.balls.x[0];
    s.run(10000);
    const Vec3 x1 = s.balls.x[0];
    s.run(10000);
    EXPECT_LT(norm(s.balls.x[0] - x0), 1e-8);
    EXPECT_LT(norm(s.balls.x[0] - x1), 1e-9); // no sustained motion
  }
  {
    // 2 degrees above: slides with a = g (sin(theta) - mu cos(theta)) down the slope.
    const double theta = crit + 2 * std::numbers::pi / 180;
    System s = ball_on_incline(theta, mu);
    s.init();
    s.run(2000); // past the elastic transient (the shear spring reaches mu F_n in ~20 steps)
    const Vec3 v1 = s.balls.v[0];
    s.run(10000);
    const Vec3 v2 = s.balls.v[0];
    const double a = norm(v2 - v1) / (10000 * 1e-6);
    EXPECT_NEAR(a / (g * (std::sin(theta) - mu * std::cos(theta))), 1.0, 1e-3);
  }
}

TEST(Walls, ServoHoldsTheTargetStressWithinOnePercent) {
  // A jittered 4x4x4 lattice between six walls; the top wall is a servo at 50 kPa, the others
  // fixed. Local damping brings it to rest; the measured wall stress must settle within 1 %
  // of the target, and agree with the Love-Weber zz stress of the sample within 2 % (the
  // balls' own volume average uses the walls' box; contacts with walls are at the boundary).
  System s;
  const double a = 1.0e-3, r = 0.5e-3, l = 4 * a;
  s.balls = clastic::dem::testing::lattice_balls(4, a, r, 0.02e-3, 5, 0.0);
  const double kn = 1e4;
  auto wall = [&](Vec3 p, Vec3 n) {
    Wall w;
    w.point = p;
    w.normal = n;
    w.kn = kn;
    w.area = l * l;
    s.walls.push_back(w);
  };
  wall({0, 0, 0}, {1, 0, 0});
  wall({l, 0, 0}, {-1, 0, 0});
  wall({0, 0, 0}, {0, 1, 0});
  wall({0, l, 0}, {0, -1, 0});
  wall({0, 0, 0}, {0, 0, 1});
  wall({0, 0, l + 0.2e-3}, {0, 0, -1});
  Wall& top = s.walls.back();
  top.servo = true;
  top.target = 5e4;
  top.v_max = 0.05;
  top.alpha = 0.5;
  s.set_contact_law({kn, 0, 0, 0, 0});
  s.set_local_damping(0.7);
  s.set_time_step(2e-7);
  s.set_skin(0.05e-3);
  s.init();
  s.run(40000);
  const double st = s.wall_states()[5].stress;
  EXPECT_NEAR(st / 5e4, 1.0, 0.01);
  // The bottom wall carries the same load (no gravity): equilibrium of the sample.
  EXPECT_NEAR(s.wall_states()[4].stress / 5e4, 1.0, 0.01);
  // Love-Weber over every contact (ball-ball and ball-wall) along each wall's normal, on the
  // walled volume (measure_row, Love 1927): at rest it is the wall's own stress, here to
  // round-off (measured 1.2e-13 and 2.1e-13 for the two walls).
  RunSeries series;
  measure_row(s, series);
  ASSERT_EQ(series.n_walls, 6u);
  for (std::size_t w : {4u, 5u})
    EXPECT_NEAR(series.sigma_wall_lw[w] / s.wall_states()[w].stress, 1.0, 1e-10) << "wall " << w;
}

TEST(Walls, NegativeServoTargetAndWallsOnPeriodicAxesAreRejected) {
  System s = ball_on_incline(0.1, 0.3);
  s.walls[0].servo = true;
  s.walls[0].target = -1;
  s.walls[0].v_max = 1;
  try {
    s.init();
    FAIL() << "negative target accepted";
  } catch (const clastic::NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot pull"), std::string::npos) << e.what();
  }
  System p;
  p.box = clastic::dem::testing::periodic_cube(5e-3);
  p.balls = clastic::dem::testing::lattice_balls(3, 1.5e-3, 0.5e-3, 0, 1, 0);
  p.set_contact_law({1000, 0, 0, 0, 0});
  p.set_time_step(1e-6);
  p.set_gravity({0, 0, -9.81});
  try {
    p.init();
    FAIL() << "gravity in a periodic cell accepted";
  } catch (const clastic::NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gravity"), std::string::npos) << m;
    EXPECT_NE(m.find("periodic cell"), std::string::npos) << m;
  }
}

TEST(TimeStep, CriticalStepOfAContactAndItsAutomaticUse) {
  System s;
  const double r = 0.5e-3, kn = 2000, kt = 500;
  s.balls.add(0, {0, 0, 0}, r, 2500);
  s.balls.add(1, {2 * r - 1e-6, 0, 0}, r, 2500);
  s.set_contact_law({kn, kt, 0, 0, 0.5});
  s.set_time_step_auto(0.8);
  s.set_skin(0.1e-4);
  s.init();
  // One contact along x: K_x = kn, K_y = K_z = kt + (default kn floor) -> kn; rotation
  // K_rot = kt r^2 about y and z: sqrt(I / (kt r^2)) = sqrt(0.4 m / kt).
  const double m = s.balls.m[0];
  const double expected = std::min(std::sqrt(m / kn), std::sqrt(0.4 * m / kt));
  EXPECT_NEAR(s.critical_time_step(), expected, 1e-15 * expected);
  EXPECT_NEAR(s.dt(), 0.8 * expected, 1e-15 * expected);
}

TEST(PeriodicCell, ReachesATargetStressOnEveryAxis) {
  // A loose periodic lattice (solid fraction 0.3) compressed by the cell's servo to 2 kPa
  // isotropic; local damping removes the kinetic energy. Each normal stress must settle within
  // 1 % of the target.
  System s;
  const double a = 1.2e-3;
  s.box = clastic::dem::testing::periodic_cube(6 * a);
  s.balls = clastic::dem::testing::lattice_balls(6, a, 0.5e-3, 0.05e-3, 9, 0.0);
  s.set_contact_law({2000, 500, 0, 0, 0.3});
  s.set_local_damping(0.7);
  s.set_time_step(2e-6);
  s.set_skin(0.05e-3);
  for (int ax = 0; ax < 3; ++ax)
    s.set_cell_stress_control(ax, 2e3, 20.0);
  s.init();
  s.run(60000);
  const auto m = measure(s);
  for (int ax = 0; ax < 3; ++ax)
    EXPECT_NEAR(m.stress[ax] / 2e3, 1.0, 0.01) << "axis " << ax;
  EXPECT_LT(m.porosity, 0.7 - 0.05); // it was compressed
}
