#include "clastic/dem/io/scene_geometry.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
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

namespace {

// A cell grid over the scene's balls for the set-up searches (linear instead of all pairs):
// cells at least `reach` wide, so that every pair closer than `reach` (through its nearest
// image on periodic axes) lies in neighbouring cells. Periodic axes wrap; on an axis with fewer
// than three cells every cell is a neighbour (no cell is visited twice); open axes clamp, which
// only merges cells. Balls are kept per cell in insertion order.
class BallGrid {
public:
  BallGrid(const Box& box, Vec3 lo, Vec3 hi, double reach, std::size_t n_expected) : lo_(lo) {
    // At most about 8 cells per ball (and 2^21 in all), larger cells otherwise.
    const Vec3 ext = hi - lo;
    const double vol = std::max(ext.x, reach) * std::max(ext.y, reach) * std::max(ext.z, reach);
    const double max_cells = std::min(8.0 * double(n_expected) + 64.0, double(1 << 21));
    const double cut = std::max({reach, std::cbrt(vol / max_cells), 1e-300});
    for (int a = 0; a < 3; ++a) {
      per_[a] = box.periodic[a];
      nc_[a] = std::max(1, int(std::floor(ext[a] / cut)));
      cs_[a] = nc_[a] > 1 ? ext[a] / nc_[a] : std::max(ext[a], cut);
    }
    cells_.resize(std::size_t(nc_[0]) * std::size_t(nc_[1]) * std::size_t(nc_[2]));
  }
  void insert(std::uint32_t b, const Vec3& x) { cells_[index(x)].push_back(b); }
  // f(b) for every ball in the cells around x, each once.
  template <class F> void for_near(const Vec3& x, F&& f) const {
    int c[3], from[3], to[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = coord(a, x[a]);
      if (nc_[a] < 3) {
        from[a] = 0, to[a] = nc_[a] - 1;
      } else if (per_[a]) {
        from[a] = c[a] - 1, to[a] = c[a] + 1;
      } else {
        from[a] = std::max(0, c[a] - 1), to[a] = std::min(nc_[a] - 1, c[a] + 1);
      }
    }
    for (int k = from[2]; k <= to[2]; ++k)
      for (int j = from[1]; j <= to[1]; ++j)
        for (int i = from[0]; i <= to[0]; ++i) {
          const std::size_t cell =
              std::size_t(wrap(0, i)) +
              std::size_t(nc_[0]) *
                  (std::size_t(wrap(1, j)) + std::size_t(nc_[1]) * std::size_t(wrap(2, k)));
          for (const std::uint32_t b : cells_[cell])
            f(b);
        }
  }

private:
  Vec3 lo_, cs_;
  int nc_[3] = {1, 1, 1};
  bool per_[3] = {false, false, false};
  std::vector<std::vector<std::uint32_t>> cells_;

  int wrap(int a, int c) const { return (c % nc_[a] + nc_[a]) % nc_[a]; }
  int coord(int a, double x) const {
    const double u = std::floor((x - lo_[a]) / cs_[a]);
    if (per_[a]) return wrap(a, int(std::clamp(u, -1e9, 1e9)));
    return int(std::clamp(u, 0.0, double(nc_[a] - 1)));
  }
  std::size_t index(const Vec3& x) const {
    return std::size_t(coord(0, x.x)) +
           std::size_t(nc_[0]) *
               (std::size_t(coord(1, x.y)) + std::size_t(nc_[1]) * std::size_t(coord(2, x.z)));
  }
};

// Grid extent: the box on periodic axes, the balls' span on open ones.
BallGrid grid_of(const Particles& p, const Box& box, double reach) {
  Vec3 lo = box.lo, hi = box.hi;
  for (int a = 0; a < 3; ++a) {
    if (box.periodic[a]) continue;
    lo[a] = 1e300, hi[a] = -1e300;
    for (std::size_t b = 0; b < p.size(); ++b) {
      lo[a] = std::min(lo[a], p.x[b][a]);
      hi[a] = std::max(hi[a], p.x[b][a]);
    }
    if (p.size() == 0) lo[a] = hi[a] = 0;
  }
  BallGrid g(box, lo, hi, reach, p.size());
  for (std::size_t b = 0; b < p.size(); ++b)
    g.insert(std::uint32_t(b), p.x[b]);
  return g;
}

// Partners j > i of ball i within `reach_extra` of contact (r_i + r_j + extra, nearest
// image), ascending: the order of the all-pairs loops these searches replace.
template <class Keep>
void partners(const BallGrid& g, const Particles& p, const Box& box, std::size_t i, Keep&& keep,
              std::vector<std::uint32_t>& out) {
  out.clear();
  g.for_near(p.x[i], [&](std::uint32_t j) {
    if (j > i && keep(j, nearest_separation(box, p.x[i], p.x[j]))) out.push_back(j);
  });
  std::sort(out.begin(), out.end());
}

double largest_radius(const Particles& p) {
  double r = 0;
  for (double x : p.r)
    r = std::max(r, x);
  return r;
}

} // namespace

void generate_balls(const GenerateSpec& spec, const Box& box, Particles& out) {
  std::mt19937_64 rng(spec.seed);
  auto uniform = [&rng] { return double(rng() >> 11) * 0x1.0p-53; };
  const Vec3 len = box.length();
  for (int a = 0; a < 3; ++a)
    if (!box.periodic[a] && !(len[a] > 2 * spec.r_max))
      throw NumericalError(fmt::format("the box is narrower than a ball along {}", "xyz"[a]));
  const std::int64_t id0 = out.size() ? out.id.back() + 1 : 0;
  // Balls already there and those placed so far, in a grid of cells 2 r_max wide (the reach of
  // any overlap): each attempt tests the balls of 27 cells, not all of them.
  const double reach = 2 * std::max(spec.r_max, largest_radius(out));
  Vec3 glo = box.lo, ghi = box.hi;
  for (int a = 0; a < 3; ++a)
    for (std::size_t b = 0; b < out.size(); ++b)
      if (!box.periodic[a])
        glo[a] = std::min(glo[a], out.x[b][a]), ghi[a] = std::max(ghi[a], out.x[b][a]);
  BallGrid grid(box, glo, ghi, reach, out.size() + spec.n);
  for (std::size_t b = 0; b < out.size(); ++b)
    grid.insert(std::uint32_t(b), out.x[b]);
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
      grid.for_near(c, [&](std::uint32_t b) {
        const Vec3 d = nearest_separation(box, c, out.x[b]);
        const double rs = r + out.r[b];
        placed = placed && dot(d, d) >= rs * rs;
      });
      if (placed) {
        grid.insert(std::uint32_t(out.size()), c);
        out.add(id0 + std::int64_t(k), c, r, spec.density);
      }
    }
    if (!placed)
      throw NumericalError(fmt::format("ball {} of {} found no free place in {} attempts (solid "
                                       "fraction so far {:.3f})",
                                       k + 1, spec.n, spec.max_attempts, [&] {
                                         double v = 0;
                                         for (double r : out.r)
                                           v += 4.18879020478639 * r * r * r;
                                         return v / box.volume();
                                       }()));
  }
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_within_gap(const Particles& p,
                                                                      const Box& box, double gap) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  const BallGrid g = grid_of(p, box, 2 * largest_radius(p) + std::max(gap, 0.0));
  std::vector<std::uint32_t> js;
  for (std::size_t i = 0; i < p.size(); ++i) {
    partners(
        g, p, box, i,
        [&](std::uint32_t j, const Vec3& d) {
          const double reach = p.r[i] + p.r[j] + gap;
          return dot(d, d) <= reach * reach;
        },
        js);
    for (const std::uint32_t j : js)
      out.emplace_back(std::uint32_t(i), j);
  }
  return out;
}

void check_geometry(const Particles& p, const Box& box, double margin, const Section& sec) {
  const Vec3 len = box.length();
  auto finite = [](const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  auto vec = [](const Vec3& v) { return fmt::format("({:g}, {:g}, {:g})", v.x, v.y, v.z); };
  for (std::size_t b = 0; b < p.size(); ++b) {
    const std::string who = fmt::format("ball {}", p.id[b]);
    auto fail = [&](const std::string& problem, const std::string& allowed) {
      throw InputError(sec.where(), sec.path(), who, problem, allowed);
    };
    if (!finite(p.x[b]) || !std::isfinite(p.r[b]) || !finite(p.v[b]))
      fail(fmt::format("{}: centre {}, radius {:g}, velocity {}: not finite", who, vec(p.x[b]),
                       p.r[b], vec(p.v[b])),
           "finite numbers (no nan or inf)");
    for (int a = 0; a < 3; ++a)
      if (std::abs(p.x[b][a]) > kMaxCoordinate)
        fail(fmt::format("{}: centre {} is too far from the origin", who, vec(p.x[b])),
             fmt::format("|coordinate| <= {:g} m", kMaxCoordinate));
    if (!(p.r[b] > 0) || p.r[b] > kMaxCoordinate)
      fail(fmt::format("{}: radius {:g}", who, p.r[b]),
           fmt::format("0 < radius <= {:g} m", kMaxCoordinate));
    if (!(std::isfinite(p.m[b]) && p.m[b] > 0 && std::isfinite(p.inv_m[b]) &&
          std::isfinite(p.inv_i[b])))
      fail(fmt::format("{}: mass {:g} kg from its radius and density", who, p.m[b]),
           "a finite positive mass (density x 4/3 pi r^3) and a finite inverse");
    for (int a = 0; a < 3; ++a) {
      if (box.periodic[a]) continue;
      const double lo = box.lo[a] - margin * len[a], hi = box.hi[a] + margin * len[a];
      if (p.x[b][a] < lo || p.x[b][a] > hi)
        fail(fmt::format("{}: centre {} lies outside the box along {} by more than "
                         "particles.escape_margin = {:g} x the box edge",
                         who, vec(p.x[b]), "xyz"[a], margin),
             fmt::format("{} in [{:g}, {:g}]", "xyz"[a], lo, hi));
    }
  }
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
  // The first offending pair in (i, j) order, as the all-pairs loop found it.
  const BallGrid g = grid_of(p, box, 2 * largest_radius(p));
  std::vector<std::uint32_t> js;
  for (std::size_t i = 0; i < p.size(); ++i) {
    partners(
        g, p, box, i,
        [&](std::uint32_t j, const Vec3& d) {
          const double rs = p.r[i] + p.r[j];
          return dot(d, d) < rs * rs;
        },
        js);
    for (const std::uint32_t j : js) {
      const double rs = p.r[i] + p.r[j];
      const Vec3 d = nearest_separation(box, p.x[i], p.x[j]);
      const double overlap = rs - norm(d), allowed = max_overlap * std::min(p.r[i], p.r[j]);
      if (overlap <= allowed) continue;
      throw InputError(sec.where(), sec.path(), fmt::format("balls {} and {}", p.id[i], p.id[j]),
                       fmt::format("impossible geometry: balls {} and {} overlap by {:.4g} m "
                                   "({:.3g} of the smaller radius)",
                                   p.id[i], p.id[j], overlap, overlap / std::min(p.r[i], p.r[j])),
                       fmt::format("overlap <= particles.max_overlap = {:g} of the smaller radius",
                                   max_overlap));
    }
  }
}

} // namespace clastic::dem
