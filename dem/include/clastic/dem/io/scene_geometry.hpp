// Geometry of a scene's initial state: random placement without overlap, the overlap check of
// given balls, and the pairs to bond. Set-up only (run once); each search goes through a cell
// grid (cells one contact reach wide), so its cost is linear in the number of balls, and it
// returns exactly what the all-pairs search would (same pairs, same order, same first error).
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/dem/engine/box.hpp"
#include "clastic/dem/engine/particles.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace clastic::dem {

struct GenerateSpec {
  std::size_t n = 0;
  double r_min = 0, r_max = 0, density = 0;
  std::uint64_t seed = 1;
  long max_attempts = 1000;
};

/// Random sequential addition (Widom 1966): each ball tries up to max_attempts uniformly drawn
/// centres and keeps the first without overlap. Deterministic for a seed (mt19937_64 with the
/// 53-bit mantissa taken directly, not std::uniform_real_distribution, whose output the
/// standard leaves to the library). Throws NumericalError when the box is too full.
void generate_balls(const GenerateSpec& spec, const Box& box, Particles& out);

/// Separation x_i - x_j through the nearest periodic image.
[[nodiscard]] Vec3 nearest_separation(const Box& box, const Vec3& xi, const Vec3& xj);

/// Pairs (i < j) whose surface gap is below `gap` (overlapping pairs included).
[[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>>
pairs_within_gap(const Particles& p, const Box& box, double gap);

/// Largest |coordinate| of a box corner or ball centre and largest radius [m]: far beyond any
/// granular sample, small enough that differences and cell counts stay finite.
inline constexpr double kMaxCoordinate = 1e12;

/// Checks made before any grid is built (docs/input-checks.md). Throws InputError at `sec`
/// naming the first ball (user id) whose centre, radius or velocity is not finite, whose centre
/// or radius exceeds kMaxCoordinate, whose mass is not finite and positive, or whose centre
/// lies outside the box on an open axis by more than `margin` x the box edge along it.
void check_geometry(const Particles& p, const Box& box, double margin, const Section& sec);

/// Throws InputError at `sec` naming the first overlapping balls (user ids) whose overlap
/// exceeds `max_overlap` x the smaller radius, and balls outside a periodic box.
void check_overlaps(const Particles& p, const Box& box, double max_overlap, const Section& sec);

} // namespace clastic::dem
