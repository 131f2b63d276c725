#include "clastic/dem/io/granular20k.hpp"

namespace clastic::dem::granular20k {

void setup(System& s, const BallFile& initial, double skin, long n_steps_a) {
  s.balls = initial.balls;
  s.box = initial.box;
  s.set_contact_law({kn, ks, gamma_n, gamma_t, mu});
  s.set_time_step(dt);
  s.set_skin(skin);
  // The edge shrinks linearly in time: constant edge velocity (LAMMPS fix deform "final").
  const Vec3 l0 = s.box.length();
  const double rate = -(1.0 - edge_scale) / (double(n_steps_a) * dt);
  s.set_box_velocity(rate * l0);
}

} // namespace clastic::dem::granular20k
