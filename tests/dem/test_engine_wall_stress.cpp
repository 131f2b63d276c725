// Wall stress beside the Love-Weber stress (issue 3 item 5, "both, with their agreement"): on a
// walled sample at rest, the Love-Weber average over every contact (ball-ball and ball-wall)
// along each wall's normal equals the wall's stress, since the mean stress of a body in
// equilibrium is (1/V) sum x (x) F over its boundary forces (Love 1927). The run series keeps
// both and their relative difference (measure_row).
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/io/run.hpp"
#include "clastic/dem/io/scene_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::dem;

TEST(EngineWallStress, WallAndLoveWeberStressAgreeOnASettledSample) {
  // 150 polydisperse balls placed at random in an 8 mm cube (solid fraction 0.15), six walls
  // servoed to 10 kPa compress them into a packing; friction 0.3 between balls, local damping.
  System s;
  const double l = 8e-3;
  s.box.lo = {0, 0, 0};
  s.box.hi = {l, l, l};
  GenerateSpec g;
  g.n = 150;
  g.r_min = 0.4e-3;
  g.r_max = 0.6e-3;
  g.density = 2500;
  g.seed = 4;
  generate_balls(g, s.box, s.balls);
  const double kn = 1e4, target = 1e4;
  for (int a = 0; a < 3; ++a)
    for (const double side : {1.0, -1.0}) {
      Wall w;
      w.normal = {};
      w.normal[a] = side;
      w.point = {};
      if (side < 0) w.point[a] = l;
      w.kn = kn;
      w.area = l * l; // nominal: the servo's target then holds on the start area
      w.servo = true;
      w.target = target;
      w.v_max = 0.2;
      w.alpha = 0.5;
      s.walls.push_back(w);
    }
  s.set_contact_law({kn, 0.5 * kn, 0, 0, 0.3});
  s.set_local_damping(0.7);
  s.set_time_step(2e-7); // 0.1 of sqrt(m_min / kn)
  s.set_skin(0.05e-3);
  s.init();
  s.run(80000);
  RunSeries series;
  measure_row(s, series);
  ASSERT_EQ(series.n_walls, 6u);
  const Measures m = measure(s, walled_volume(s));
  ASSERT_GT(m.n_contacts, 150);  // a packing, not a gas
  ASSERT_LT(m.unbalanced, 0.01); // at rest: what the identity needs
  for (std::size_t w = 0; w < 6; ++w) {
    const double sw = series.sigma_wall[w], lw = series.sigma_wall_lw[w];
    ASSERT_GT(sw, 0.5 * target) << "wall " << w;
    // What is left of the identity at rest: the unbalanced forces (ratio below 1e-2 of the
    // mean contact force) and the kinetic stress; 2 % bounds both.
    EXPECT_NEAR(sw / lw, 1.0, 0.02) << "wall " << w << ": wall " << sw << " Pa, Love-Weber " << lw;
    EXPECT_DOUBLE_EQ(series.sigma_wall_difference[w], (sw - lw) / std::abs(lw));
  }
  // The face area of a wall is that of the walled box (the walls moved in).
  const Vec3 ext = walled_extent(s);
  EXPECT_NEAR(wall_face_area(s, 4), ext.x * ext.y, 1e-12 * l * l);
  EXPECT_LT(ext.z, 0.95 * l);
}
