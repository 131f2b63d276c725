// The particle store: flat arrays, one per field (structure of arrays), indexed by ball.
// Spheres with translational and rotational degrees of freedom; inertia I = 2/5 m r^2.
#pragma once

#include "clastic/dem/engine/vec3.hpp"

#include <cstdint>
#include <vector>

namespace clastic::dem {

struct Particles {
  std::vector<Vec3> x;          ///< position [m]
  std::vector<Vec3> v;          ///< velocity [m/s]
  std::vector<Vec3> w;          ///< spin (angular velocity) [rad/s]
  std::vector<Vec3> f;          ///< force [N] (after the force pass: total, damped where enabled)
  std::vector<Vec3> t;          ///< torque [N m]
  std::vector<double> r;        ///< radius [m]
  std::vector<double> m;        ///< mass [kg] (scaled where density scaling is on)
  std::vector<double> inv_m;    ///< 1 / m
  std::vector<double> inv_i;    ///< 1 / I, I = 2/5 m r^2
  std::vector<std::int64_t> id; ///< user identifier (stable across runs)
  std::vector<std::int32_t> grain; ///< grain (agglomerate) id, -1 for a free ball

  [[nodiscard]] std::size_t size() const { return x.size(); }

  /// Append a ball of radius `radius` [m] and density `density` [kg/m^3].
  void add(std::int64_t ball_id, Vec3 pos, double radius, double density, Vec3 vel = {},
           std::int32_t grain_id = -1);
  /// Set the mass of ball `b` (and its inertia, I = 2/5 m r^2).
  void set_mass(std::size_t b, double mass);
};

} // namespace clastic::dem
