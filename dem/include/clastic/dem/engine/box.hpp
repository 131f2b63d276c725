// The simulation domain: an axis-aligned box, each axis periodic or open (open axes are bounded
// by walls, if any). A periodic box deforms affinely: its edge lengths change and every ball
// position is remapped with them about the fixed lower corner (Allen & Tildesley 2017, sec. 5.x).
#pragma once

#include "clastic/dem/engine/vec3.hpp"

#include <array>

namespace clastic::dem {

struct Box {
  Vec3 lo, hi; ///< corners [m] (used on periodic axes)
  std::array<bool, 3> periodic{false, false, false};

  [[nodiscard]] Vec3 length() const { return hi - lo; }
  [[nodiscard]] double volume() const {
    const Vec3 l = length();
    return l.x * l.y * l.z;
  }
  [[nodiscard]] bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  [[nodiscard]] bool fully_periodic() const { return periodic[0] && periodic[1] && periodic[2]; }
};

/// Periodic image offsets: pair displacement d = x_i - x_j + image_shift(k, L), where k encodes
/// (sx, sy, sz) in {-1, 0, 1}^3 as (sx+1) + 3 (sy+1) + 9 (sz+1). Storing the integer code (not
/// the vector) keeps pairs valid while the box deforms between neighbour-list builds.
constexpr int image_code(int sx, int sy, int sz) {
  return (sx + 1) + 3 * (sy + 1) + 9 * (sz + 1);
}
constexpr int kNoImage = image_code(0, 0, 0);

struct ImageShifts {
  std::array<Vec3, 27> s{};
  void update(Vec3 length) {
    for (int k = 0; k < 27; ++k)
      s[k] = {(k % 3 - 1) * length.x, ((k / 3) % 3 - 1) * length.y, (k / 9 - 1) * length.z};
  }
};

} // namespace clastic::dem
