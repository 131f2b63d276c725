// Reading balls from the shared benchmark format (../shared/bench/README.md):
//   # box xlo xhi ylo yhi zlo zhi periodic xyz
//   id,x,y,z,radius,density,vx,vy,vz
//   one line per ball, SI units.
#pragma once

#include "clastic/dem/box.hpp"
#include "clastic/dem/particles.hpp"

#include <string>

namespace clastic::dem {

struct BallFile {
  Particles balls;
  Box box;
};

/// Throws InputError with file:line for malformed lines.
[[nodiscard]] BallFile read_ball_csv(const std::string& path);

} // namespace clastic::dem
