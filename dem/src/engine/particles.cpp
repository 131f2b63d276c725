#include "clastic/dem/engine/particles.hpp"

#include <numbers>

namespace clastic::dem {

void Particles::add(std::int64_t ball_id, Vec3 pos, double radius, double density, Vec3 vel,
                    std::int32_t grain_id) {
  x.push_back(pos);
  v.push_back(vel);
  w.push_back({});
  f.push_back({});
  t.push_back({});
  r.push_back(radius);
  m.push_back(0);
  inv_m.push_back(0);
  inv_i.push_back(0);
  id.push_back(ball_id);
  grain.push_back(grain_id);
  set_mass(size() - 1, density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius);
}

void Particles::set_mass(std::size_t b, double mass) {
  m[b] = mass;
  inv_m[b] = 1.0 / mass;
  inv_i[b] = 1.0 / (0.4 * mass * r[b] * r[b]);
}

} // namespace clastic::dem
