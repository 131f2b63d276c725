// A prepared soil sample: crushable grains in a cubic box of six rigid walls (seed paper
// sections 3-5; docs/soil-samples.md). The contract between sample preparation
// (sample_prepare*.cpp) and the laboratory protocols that load it (lab*.cpp): a prepared sample
// is saved once and reused by every test and probe that starts from it.
#pragma once

#include "clastic/dem/engine/system.hpp"

#include <array>
#include <cstdint>
#include <numbers>
#include <string>

namespace clastic::dem {

/// The six walls of the sample box, in this order in System::walls; normals point inward.
/// z is the axial (vertical, sigma_1) direction of the laboratory tests.
enum BoxWall : int { XLo = 0, XHi = 1, YLo = 2, YHi = 3, ZLo = 4, ZHi = 5 };

struct Sample {
  /// Balls (Particles::grain = 0 .. n_grains-1), contact bonds with their final strengths, the
  /// six walls in BoxWall order, contact law and damping of the tests; init() has been called,
  /// the state is the equilibrium reached at the end of preparation.
  System system;
  std::int32_t n_grains = 0;
  double grain_diameter = 0; ///< D, the grains' bounding diameter [m] (5 d for HCP-57)
  double ball_diameter = 0;  ///< d [m]
  std::uint64_t seed = 0;    ///< preparation seed
  std::string input;         ///< text of the preparation input (provenance)
};

/// Edge lengths of the box from the wall positions [m].
[[nodiscard]] inline Vec3 box_size(const System& s) {
  const auto& w = s.walls;
  return {w[XHi].point.x - w[XLo].point.x, w[YHi].point.y - w[YLo].point.y,
          w[ZHi].point.z - w[ZLo].point.z};
}

/// Macro void ratio: each grain counted as a solid sphere of diameter D (docs/soil-samples.md),
/// e = V_box / (n_grains pi D^3 / 6) - 1.
[[nodiscard]] inline double macro_void_ratio(const Sample& s) {
  const Vec3 L = box_size(s.system);
  const double vs =
      s.n_grains * std::numbers::pi * s.grain_diameter * s.grain_diameter * s.grain_diameter / 6.0;
  return L.x * L.y * L.z / vs - 1.0;
}

/// Ball-level void ratio: the solid is the balls themselves, e = V_box / sum(4/3 pi r^3) - 1.
[[nodiscard]] double ball_void_ratio(const System& s);

/// Contacts of a sample at its last force pass, by kind: touching ball pairs of two grains,
/// touching pairs within a grain (where a bond broke: intact bonds are not contacts), and
/// ball-wall contacts summed over the six walls.
struct SampleContacts {
  long grain_grain = 0;
  long within_grain = 0;
  long wall = 0;
};
[[nodiscard]] SampleContacts count_contacts(const System& s);

/// Save / load a prepared sample (one file, written atomically; the configuration of the System
/// (contact law, effects, walls, time step, damping) and its complete state, so that a loaded
/// sample steps bitwise as the saved one would). IoError for a missing, truncated or foreign
/// file.
void write_sample(const std::string& path, const Sample& s);
[[nodiscard]] Sample read_sample(const std::string& path);

} // namespace clastic::dem
