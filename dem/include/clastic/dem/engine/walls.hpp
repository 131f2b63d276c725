// Planar rigid walls (PFC "wall"): a plane through `point` with unit `normal` pointing into the
// sample; balls touching it feel the linear contact law with the wall's own stiffness and
// friction (shear history per ball and wall, kept across neighbour rebuilds).
//
// Motion: velocity-controlled (`velocity` fixed), or stress-controlled by a servo (PFC 3 manual,
// "servo-mechanism"; docs/lab-tests.md, "Servo"):
//   v_n = -G (sigma_measured - sigma_target),  G = alpha A / (kn_wall N_c dt),
// along the normal (a wall over its target retreats), N_c >= 1 the wall's contacts, A its area,
// capped at |v_n| <= v_max. A wall cannot pull, so a negative target is rejected; a zero target
// gives v = 0 once out of contact.
#pragma once

#include "clastic/dem/engine/vec3.hpp"

#include <cstdint>
#include <vector>

namespace clastic::dem {

struct Wall {
  Vec3 point;            ///< a point of the plane [m]
  Vec3 normal{0, 0, 1};  ///< unit normal into the sample
  double kn = 0, ks = 0; ///< normal and shear stiffness [N/m]
  double friction = 0;   ///< friction [-]
  Vec3 velocity;         ///< imposed velocity [m/s] (velocity control)
  bool servo = false;    ///< stress control along the normal
  double target = 0;     ///< servo target normal stress [Pa], >= 0
  double area = 1;       ///< area the stress refers to [m^2]
  double alpha = 0.5;    ///< servo relaxation factor [-] (0, 1]
  double v_max = 0;      ///< servo velocity cap [m/s] (> 0)
};

/// What a wall measured in the last step.
struct WallState {
  Vec3 force;        ///< force exerted on the wall by the balls [N]
  double stress = 0; ///< normal stress on the wall, compression positive [Pa]
  long n_contacts = 0;
  double work = 0; ///< work done by the wall on the balls, accumulated [J]
};

} // namespace clastic::dem
