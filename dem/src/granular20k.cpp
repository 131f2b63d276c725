#include "clastic/dem/granular20k.hpp"

#include <filesystem>

namespace clastic::dem::granular20k {

void setup(System& s, const BallFile& initial, double skin, long n_steps_a) {
  s.balls = initial.balls;
  s.box = initial.box;
  s.set_contact_law({kn, kt, gamma_n, gamma_t, mu});
  s.set_time_step(dt);
  s.set_skin(skin);
  // The edge shrinks linearly in time: constant edge velocity (LAMMPS fix deform "final").
  const Vec3 l0 = s.box.length();
  const double rate = -(1.0 - edge_scale) / (double(n_steps_a) * dt);
  s.set_box_velocity(rate * l0);
}

std::string locate_initial(const std::string& start) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(start, ec);
  for (int up = 0; up < 8 && !p.empty(); ++up) {
    for (const char* rel : {"shared/bench/granular20k_initial.csv", "bench/granular20k_initial.csv"}) {
      const fs::path c = p / rel;
      if (fs::exists(c, ec)) return c.string();
    }
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  return "";
}

} // namespace clastic::dem::granular20k
