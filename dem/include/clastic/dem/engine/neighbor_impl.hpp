// Template part of NeighborSearch::build (the exclusion predicate inlines).
#pragma once

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace clastic::dem {

template <class Exclude>
void NeighborSearch::build(Particles& p, const Box& box, PairList& out, Exclude&& exclude) {
  const std::size_t n = p.size();
  const bool par = n >= min_parallel_;
  Vec3 lo, cs;
  bin(p, box, lo, cs);
  const int nx = nc_[0], ny = nc_[1], nz = nc_[2];
  const Vec3 len = box.length();
  const double skin = skin_;
  const auto* cell_start = cell_start_.data();
  const auto* cell_balls = cell_balls_.data();
  const auto* cell_of = cell_of_.data();
  const Vec3* x = p.x.data();
  const double* r = p.r.data();
  const bool per[3] = {periodic_[0], periodic_[1], periodic_[2]};

  // Visit every candidate j > i of ball i in the 27 cells around it, with its image code.
  auto visit = [&](std::uint32_t i, auto&& emit) {
    const int c = int(cell_of[i]);
    const int cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    for (int dz = -1; dz <= 1; ++dz) {
      int kz = cz + dz, sz = 0;
      if (kz < 0 || kz >= nz) {
        if (!per[2]) continue;
        sz = kz < 0 ? 1 : -1; // j's image sits one box below (above): d gains +L (-L)
        kz = kz < 0 ? nz - 1 : 0;
      }
      for (int dy = -1; dy <= 1; ++dy) {
        int ky = cy + dy, sy = 0;
        if (ky < 0 || ky >= ny) {
          if (!per[1]) continue;
          sy = ky < 0 ? 1 : -1;
          ky = ky < 0 ? ny - 1 : 0;
        }
        for (int dx = -1; dx <= 1; ++dx) {
          int kx = cx + dx, sx = 0;
          if (kx < 0 || kx >= nx) {
            if (!per[0]) continue;
            sx = kx < 0 ? 1 : -1;
            kx = kx < 0 ? nx - 1 : 0;
          }
          const Vec3 shift{sx * len.x, sy * len.y, sz * len.z};
          const int code = image_code(sx, sy, sz);
          const int k = kx + nx * (ky + ny * kz);
          for (std::uint32_t q = cell_start[k]; q < cell_start[k + 1]; ++q) {
            const std::uint32_t j = cell_balls[q];
            if (j <= i) continue;
            const Vec3 d = x[i] - x[j] + shift;
            const double reach = r[i] + r[j] + skin;
            if (dot(d, d) < reach * reach && !exclude(i, j)) emit(j, code);
          }
        }
      }
    }
  };

  // One visit per ball: each thread keeps its balls' pairs (sorted by j per ball) in its own
  // buffer, then, with every count known, copies them into the list at their offsets.
  found_.resize(std::size_t(par ? std::max(1, omp_get_max_threads()) : 1));
  count_.assign(n + 1, 0);
  out.first.assign(n + 1, 0);
#pragma omp parallel if (par)
  {
    const std::size_t nt = std::size_t(omp_get_num_threads()),
                      t = std::size_t(omp_get_thread_num());
    const std::size_t i0 = n * t / nt, i1 = n * (t + 1) / nt;
    Found& mine = found_[t];
    mine.j.clear();
    mine.image.clear();
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t b = mine.j.size();
      visit(std::uint32_t(i), [&](std::uint32_t j, int code) {
        mine.j.push_back(j);
        mine.image.push_back(std::uint8_t(code));
      });
      // Sort this ball's pairs by j (insertion sort: a handful of entries): a fixed order that
      // does not depend on the cell traversal, and the order the history merge relies on.
      const std::size_t e = mine.j.size();
      for (std::size_t a = b + 1; a < e; ++a) {
        const std::uint32_t jj = mine.j[a];
        const std::uint8_t im = mine.image[a];
        std::size_t c = a;
        while (c > b && mine.j[c - 1] > jj) {
          mine.j[c] = mine.j[c - 1];
          mine.image[c] = mine.image[c - 1];
          --c;
        }
        mine.j[c] = jj;
        mine.image[c] = im;
      }
      count_[i] = std::uint32_t(e - b);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i)
        out.first[i + 1] = out.first[i] + count_[i];
      const std::size_t np = out.first[n];
      reserve_growing(out.i, np), reserve_growing(out.j, np), reserve_growing(out.image, np);
      out.i.resize(np);
      out.j.resize(np);
      out.image.resize(np);
    }
    const std::uint32_t q0 = out.first[i0];
    std::copy(mine.j.begin(), mine.j.end(), out.j.begin() + q0);
    std::copy(mine.image.begin(), mine.image.end(), out.image.begin() + q0);
    for (std::size_t i = i0; i < i1; ++i)
      std::fill(out.i.begin() + out.first[i], out.i.begin() + out.first[i + 1], std::uint32_t(i));
  }
  ++n_builds_;
}

} // namespace clastic::dem
