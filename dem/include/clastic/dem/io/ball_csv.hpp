// Ball files: an initial state of balls and their box, in two formats (docs/dem-scenes.md,
// "Ball files").
//
// CSV:
//   # box xlo xhi ylo yhi zlo zhi periodic xyz
//   id,x,y,z,radius,density,vx,vy,vz
//   one line per ball, SI units.
//
// Ball record (HDF5, kind "ball_state"; the compact form of examples/bench/):
//   /box/box_lo, /box/box_hi      float64 x y z [m]
//   /box/periodic                 int64 x y z (1 periodic, 0 open)
//   /balls/ball_id                int64 n
//   /balls/<q>/significand        int64 (n or n x 3), <q> position, velocity, radius, density
//   /balls/<q>/exponent           int64, same shape
// Each number of <q> is the decimal s x 10^e, read back as the double nearest to it (as
// std::from_chars reads the same decimal from a CSV), so that a state read from a CSV and stored
// as a record reads back bitwise. The writer gives every number of a dataset the fewest
// significant digits that bring all of them back bitwise (shuffle + deflate then store about
// 5.3 bytes per 13-digit number, examples/bench/README.md). A zero's exponent carries its
// sign: 0 for +0, 1 for -0.
#pragma once

#include "clastic/dem/engine/box.hpp"
#include "clastic/dem/engine/particles.hpp"

#include <string>
#include <vector>

namespace clastic::dem {

struct BallFile {
  Particles balls;
  Box box;
  std::vector<double> density; ///< per ball, as read [kg/m^3] (balls keeps the mass)
};

/// Throws InputError with file:line for malformed lines.
[[nodiscard]] BallFile read_ball_csv(const std::string& path);

/// Write `state` as a ball record (layout above); `source` is kept as the root attribute
/// `source` (where the state came from). Reads the file back and throws IoError unless every
/// number comes back bitwise.
void write_ball_record(const std::string& path, const BallFile& state, const std::string& source);
/// Read a ball record; throws InputError naming the file for a missing or malformed dataset.
[[nodiscard]] BallFile read_ball_record(const std::string& path);
/// Either format, told by the file's first bytes (the HDF5 signature, else CSV).
[[nodiscard]] BallFile read_ball_file(const std::string& path);

} // namespace clastic::dem
