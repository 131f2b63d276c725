// Step 1 of the preparation (sample_prepare.hpp): the box for a macro void ratio, and random
// sequential addition of non-overlapping spheres in it.
#include "clastic/core/error.hpp"
#include "clastic/dem/engine/random.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace clastic::dem {

double box_edge_for(std::int32_t n_grains, double grain_diameter, double e0) {
  // e0 = V_box / V_solid - 1 with V_solid = n pi D^3 / 6 (sample.hpp, macro_void_ratio).
  const double vs = n_grains * std::numbers::pi * std::pow(grain_diameter, 3) / 6.0;
  return std::cbrt((1.0 + e0) * vs);
}

std::vector<Vec3> place_spheres(std::int32_t n, double diameter, double edge, std::uint64_t seed,
                                long attempts) {
  const double r = 0.5 * diameter;
  const double span = edge - diameter; // centres in [r, edge - r]
  if (!(span > 0))
    throw NumericalError(
        fmt::format("placement: spheres of {:g} m do not fit in a box of {:g} m", diameter, edge));
  // Cells at least one diameter wide: a sphere can only overlap spheres of its own cell and of
  // the 26 around it.
  const int nc = std::max(1, int(std::floor(edge / diameter)));
  const double cs = edge / nc;
  std::vector<std::vector<std::int32_t>> cell(std::size_t(nc) * nc * nc);
  auto cell_index = [&](double c) { return std::clamp(int(c / cs), 0, nc - 1); };
  std::vector<Vec3> out;
  out.reserve(std::size_t(n));
  Rng rng(seed);
  const double d2 = diameter * diameter;
  for (std::int32_t k = 0; k < n; ++k) {
    bool placed = false;
    for (long a = 0; a < attempts && !placed; ++a) {
      const Vec3 c{r + span * rng.uniform(), r + span * rng.uniform(), r + span * rng.uniform()};
      const int cx = cell_index(c.x), cy = cell_index(c.y), cz = cell_index(c.z);
      bool free = true;
      for (int z = std::max(0, cz - 1); z <= std::min(nc - 1, cz + 1) && free; ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(nc - 1, cy + 1) && free; ++y)
          for (int x = std::max(0, cx - 1); x <= std::min(nc - 1, cx + 1) && free; ++x)
            for (std::int32_t o : cell[std::size_t(x + nc * (y + nc * z))]) {
              const Vec3 dd = c - out[std::size_t(o)];
              if (dot(dd, dd) < d2) {
                free = false;
                break;
              }
            }
      if (!free) continue;
      cell[std::size_t(cx + nc * (cy + nc * cz))].push_back(k);
      out.push_back(c);
      placed = true;
    }
    if (!placed)
      throw NumericalError(fmt::format(
          "placement: sphere {} of {} (diameter {:g} m, box {:g} m, solid fraction {:.3f}) found "
          "no free place in {} random tries: lower sample.placement_fraction (random sequential "
          "addition jams near 0.38) or raise sample.placement_attempts",
          k + 1, n, diameter, edge, n * std::numbers::pi * d2 * diameter / 6.0 / std::pow(edge, 3),
          attempts));
  }
  return out;
}

} // namespace clastic::dem
