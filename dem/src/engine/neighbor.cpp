#include "clastic/dem/engine/neighbor.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clastic::dem {

void NeighborSearch::bin(Particles& p, const Box& box, Vec3& lo, Vec3& cs) {
  const std::size_t n = p.size();
  periodic_ = box.periodic;
  const Vec3 len = box.length();
  double rmax = 0;
  for (double r : p.r)
    rmax = std::max(rmax, r);
  rc_max_ = 2 * rmax;
  const double cut = std::max(rc_max_ + skin_, std::numeric_limits<double>::min());

  // Wrap periodic axes into [lo, hi): pairs then need at most one image.
  for (int k = 0; k < 3; ++k) {
    if (!periodic_[k]) continue;
    const double a = box.lo[k], l = len[k];
    for (std::size_t b = 0; b < n; ++b) {
      double& c = p.x[b][k];
      if (c < a || c >= a + l) c -= l * std::floor((c - a) / l);
      if (c >= a + l) c = a; // rounding at the upper edge
    }
  }
  Vec3 hi;
  for (int k = 0; k < 3; ++k) {
    if (periodic_[k]) {
      lo[k] = box.lo[k];
      hi[k] = box.hi[k];
    } else {
      lo[k] = std::numeric_limits<double>::max();
      hi[k] = std::numeric_limits<double>::lowest();
      for (std::size_t b = 0; b < n; ++b) {
        lo[k] = std::min(lo[k], p.x[b][k]);
        hi[k] = std::max(hi[k], p.x[b][k]);
      }
      if (n == 0) lo[k] = hi[k] = 0;
    }
    const double ext = hi[k] - lo[k];
    if (!(ext >= 0 && ext <= std::numeric_limits<double>::max()))
      throw NumericalError(fmt::format("neighbour grid: the balls span {:g} m along {} (a "
                                       "position is not finite)",
                                       ext, "xyz"[k]));
    nc_[k] = std::max(1, int(std::min(ext / cut, 1024.0)));
    if (periodic_[k] && nc_[k] < 3)
      throw NumericalError(fmt::format(
          "periodic box edge {} = {:g} m is shorter than three neighbour cells of {:g} m "
          "(largest contact reach plus skin): make the box larger or the skin smaller",
          "xyz"[k], ext, cut));
  }
  // Bounded grid: at most 16 cells per ball plus 4096 (and 2^27 in all), whatever the balls'
  // span (a ball far from the others would otherwise ask for 1024^3 cells). Fewer cells are
  // only wider than the cutoff, so the list is the same (each ball's pairs are sorted by j).
  const double cap = std::min(16.0 * double(n) + 4096.0, double(1 << 27));
  while (double(nc_[0]) * nc_[1] * nc_[2] > cap) {
    int k = -1;
    for (int a = 0; a < 3; ++a)
      if (nc_[a] > (periodic_[a] ? 3 : 1) && (k < 0 || nc_[a] > nc_[k])) k = a;
    if (k < 0) break;
    nc_[k] = std::max(periodic_[k] ? 3 : 1, nc_[k] / 2);
  }
  for (int k = 0; k < 3; ++k) {
    const double ext = hi[k] - lo[k];
    cs[k] = nc_[k] > 1 ? ext / nc_[k] : std::max(ext, cut);
  }
  const int ncell = nc_[0] * nc_[1] * nc_[2];
  cell_of_.resize(n);
  cell_start_.assign(std::size_t(ncell) + 1, 0);
  for (std::size_t b = 0; b < n; ++b) {
    int c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(int((p.x[b][k] - lo[k]) / cs[k]), 0, nc_[k] - 1);
    cell_of_[b] = std::uint32_t(c[0] + nc_[0] * (c[1] + nc_[1] * c[2]));
    ++cell_start_[cell_of_[b] + 1];
  }
  for (int c = 0; c < ncell; ++c)
    cell_start_[c + 1] += cell_start_[c];
  cell_balls_.resize(n);
  count_.assign(std::size_t(ncell), 0);
  for (std::size_t b = 0; b < n; ++b) {
    const auto c = cell_of_[b];
    cell_balls_[cell_start_[c] + count_[c]++] = std::uint32_t(b);
  }
  x0_ = p.x;
  l0_ = len;
}

Vec3 NeighborSearch::ratio(Vec3 length_now) const {
  Vec3 q{1, 1, 1};
  for (int k = 0; k < 3; ++k)
    if (periodic_[k]) q[k] = l0_[k] / length_now[k];
  return q;
}

bool NeighborSearch::needs_rebuild(double max_delta_sq, Vec3 length_now) const {
  double s = 1;
  for (int k = 0; k < 3; ++k)
    if (periodic_[k]) s = std::min(s, length_now[k] / l0_[k]);
  const double allowance = skin_ - rc_max_ * (1.0 / s - 1.0);
  if (allowance <= 0) return true;
  return 4.0 * max_delta_sq >= allowance * allowance;
}

std::vector<std::uint32_t> insert_pairs(PairList& p, std::size_t n,
                                        const std::vector<AddedPair>& add) {
  const std::size_t np0 = p.size(), np = np0 + add.size();
  if (np >= kAddedPair)
    throw NumericalError(
        fmt::format("pair list of {} pairs: more than the 2^31 the index holds", np));
  PairList out;
  out.i.resize(np), out.j.resize(np), out.image.resize(np);
  out.first.assign(n + 1, 0);
  std::vector<std::uint32_t> from(np);
  std::size_t a = 0, o = 0;
  for (std::size_t q = 0; q < np; ++q) {
    // Take the added pair when it sorts before the next old one by (i, j).
    const bool take_add = a < add.size() && (o == np0 || add[a].i < p.i[o] ||
                                             (add[a].i == p.i[o] && add[a].j < p.j[o]));
    if (take_add) {
      out.i[q] = add[a].i, out.j[q] = add[a].j, out.image[q] = add[a].image;
      from[q] = kAddedPair | std::uint32_t(a++);
    } else {
      out.i[q] = p.i[o], out.j[q] = p.j[o], out.image[q] = p.image[o];
      from[q] = std::uint32_t(o++);
    }
    ++out.first[out.i[q] + 1];
  }
  for (std::size_t b = 0; b < n; ++b)
    out.first[b + 1] += out.first[b];
  p = std::move(out);
  return from;
}

} // namespace clastic::dem
