// Results identical for any thread count (each ball sums its own interactions in a fixed
// order): compare the whole state bitwise after a run with 1 and with 2 OpenMP threads.
#include "clastic/dem/engine/system.hpp"

#include "dem_fixtures.hpp"

#include <gtest/gtest.h>
#include <omp.h>

using namespace clastic::dem;

namespace {
// Every effect at once: periodic in x and y (shrinking), walls in z (the top one a servo),
// gravity, contact bonds between lattice neighbours (some break), friction, viscous and local
// damping, energy ledgers.
System granular_box() {
  System s;
  const double a = 1.02e-3, l = 10 * a;
  s.box = clastic::dem::testing::periodic_cube(l);
  s.box.periodic[2] = false;
  s.balls = clastic::dem::testing::lattice_balls(10, a, 0.5e-3, 0.05e-3, 17, 0.2);
  s.set_contact_law({2000, 2000.0 * 2 / 7, 2e4, 1e4, 0.5});
  s.set_time_step(1e-6);
  s.set_skin(0.05e-3);
  s.set_box_velocity(-0.1 * l / (2000 * 1e-6) * Vec3{1, 1, 0});
  for (std::uint32_t b = 0; b + 1 < s.balls.size(); b += 3)
    if (norm(s.balls.x[b] - s.balls.x[b + 1]) < 1.1e-3)
      s.bonds.add(b, b + 1, norm(s.balls.x[b] - s.balls.x[b + 1]), 4000, 4000, 2e-3, 2e-3, int(b));
  Wall bottom, top;
  bottom.normal = {0, 0, 1};
  bottom.kn = 4000;
  bottom.ks = 1000;
  bottom.friction = 0.3;
  top = bottom;
  top.point = {0, 0, l};
  top.normal = {0, 0, -1};
  top.servo = true;
  top.target = 1e3;
  top.area = l * l;
  top.v_max = 0.02;
  s.walls = {bottom, top};
  s.set_energy_tracking(true);
  s.set_local_damping(0.3);
  s.set_gravity({0, 0, -9.81});
  s.set_min_parallel(0); // threads even for this small system
  return s;
}
} // namespace

TEST(Determinism, BitwiseIdenticalForOneAndTwoThreads) {
  const int saved = omp_get_max_threads();
  System a = granular_box(), b = granular_box();
  omp_set_num_threads(1);
  a.init();
  a.run(2000);
  omp_set_num_threads(2);
  b.init();
  b.run(2000);
  omp_set_num_threads(saved);
  clastic::dem::testing::expect_threads(a, 1);
  clastic::dem::testing::expect_threads(b, 2);
  ASSERT_GT(a.n_rebuilds(), 1);
  ASSERT_EQ(a.balls.size(), b.balls.size());
  for (std::size_t k = 0; k < a.balls.size(); ++k) {
    ASSERT_EQ(a.balls.x[k], b.balls.x[k]) << k;
    ASSERT_EQ(a.balls.v[k], b.balls.v[k]) << k;
    ASSERT_EQ(a.balls.w[k], b.balls.w[k]) << k;
  }
  ASSERT_EQ(a.shear_history().size(), b.shear_history().size());
  for (std::size_t q = 0; q < a.shear_history().size(); ++q)
    ASSERT_EQ(a.shear_history()[q], b.shear_history()[q]) << q;
  EXPECT_GT(a.break_events().size(), 0u);
  ASSERT_EQ(a.break_events().size(), b.break_events().size());
  for (std::size_t k = 0; k < a.break_events().size(); ++k) {
    EXPECT_EQ(a.break_events()[k].step, b.break_events()[k].step);
    EXPECT_EQ(a.break_events()[k].ball_i, b.break_events()[k].ball_i);
    EXPECT_EQ(a.break_events()[k].position, b.break_events()[k].position);
  }
  EXPECT_EQ(a.walls[1].point, b.walls[1].point);
  EXPECT_EQ(a.energy().friction, b.energy().friction);
  EXPECT_EQ(a.energy().local_damping, b.energy().local_damping);
}
