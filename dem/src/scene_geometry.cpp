#include "clastic/dem/scene_geometry.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>

namespace clastic::dem {

Vec3 nearest_separation(const Box& box, const Vec3& xi, const Vec3& xj) {
  Vec3 d = xi - xj;
  const Vec3 len = box.length();
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a]) d[a] -= len[a] * std::nearbyint(d[a] / len[a]);
  return d;
}

void generate_balls(const GenerateSpec& spec, const Box& box, Particles& out) {
  std::mt19937_64 rng(spec.seed);
  auto uniform = [&rng] { return double(rng() >> 11) * 0x1.0p-53; };
  const Vec3 len = box.length();
  for (int a = 0; a < 3; ++a)
    if (!box.periodic[a] && !(len[a] > 2 * spec.r_max))
      throw NumericalError(fmt::format("the box is narrower than a ball along {}", "xyz"[a]));
  const std::int64_t id0 = out.size() ? out.id.back() + 1 : 0;
  for (std::size_t k = 0; k < spec.n; ++k) {
    bool placed = false;
    for (long attempt = 0; attempt < spec.max_attempts && !placed; ++attempt) {
      const double r = spec.r_min + (spec.r_max - spec.r_min) * uniform();
      Vec3 c;
      for (int a = 0; a < 3; ++a) {
        const double lo = box.periodic[a] ? box.lo[a] : box.lo[a] + r;
        const double span = box.periodic[a] ? len[a] : len[a] - 2 * r;
        c[a] = lo + span * uniform();
      }
      placed = true;
      for (std::size_t b = 0; b < out.size() && placed; ++b) {
        const Vec3 d = nearest_separation(box, c, out.x[b]);
        const double rs = r + out.r[b];
        placed = dot(d, d) >= rs * rs;
      }
      if (placed) out.add(id0 + std::int64_t(k), c, r, spec.density);
    }
    if (!placed)
      throw NumericalError(fmt::format("ball {} of {} found no free place in {} attempts (solid "
                                       "fraction so far {:.3f})",
                                       k + 1, spec.n, spec.max_attempts, [&] {
                                         double v = 0;
                                         for (double r : out.r) v += 4.18879020478639 * r * r * r;
                                         return v / box.volume();
                                       }()));
  }
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_within_gap(const Particles& p,
                                                                      const Box& box, double gap) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const Vec3 d = nearest_separation(box, p.x[i], p.x[j]);
      const double reach = p.r[i] + p.r[j] + gap;
      if (dot(d, d) <= reach * reach) out.emplace_back(std::uint32_t(i), std::uint32_t(j));
    }
  return out;
}

void check_overlaps(const Particles& p, const Box& box, double max_overlap, const Section& sec) {
  for (std::size_t b = 0; b < p.size(); ++b)
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a] && (p.x[b][a] < box.lo[a] || p.x[b][a] >= box.hi[a]))
        throw InputError(sec.where(), sec.path(), fmt::format("ball {}", p.id[b]),
                         fmt::format("impossible geometry: ball {} lies outside the periodic box "
                                     "along {} ({:g} not in [{:g}, {:g}))",
                                     p.id[b], "xyz"[a], p.x[b][a], box.lo[a], box.hi[a]),
                         "centres inside the box");
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double rs = p.r[i] + p.r[j];
      const Vec3 d = nearest_separation(box, p.x[i], p.x[j]);
      if (dot(d, d) >= rs * rs) continue;
      const double overlap = rs - norm(d), allowed = max_overlap * std::min(p.r[i], p.r[j]);
      if (overlap <= allowed) continue;
      throw InputError(sec.where(), sec.path(), fmt::format("balls {} and {}", p.id[i], p.id[j]),
                       fmt::format("impossible geometry: balls {} and {} overlap by {:.4g} m "
                                   "({:.3g} of the smaller radius)",
                                   p.id[i], p.id[j], overlap,
                                   overlap / std::min(p.r[i], p.r[j])),
                       fmt::format("overlap <= particles.max_overlap = {:g} of the smaller radius",
                                   max_overlap));
    }
}

} // namespace clastic::dem
