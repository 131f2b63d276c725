// One row of a laboratory record (lab.hpp, docs/lab-tests.md "Records").
#include "clastic/dem/lab/lab.hpp"

#include "clastic/dem/engine/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace clastic::dem {

const std::vector<double>& LabSeries::operator[](const std::string& name) const {
  for (std::size_t c = 0; c < kLabColumns.size(); ++c)
    if (name == kLabColumns[c]) return col[c];
  throw std::out_of_range("no laboratory column " + name);
}

void configure_lab_walls(System& s, const LabWalls& lw) {
  for (Wall& w : s.walls) {
    w.kn = lw.kn;
    w.ks = lw.ks;
    w.friction = lw.friction;
    w.alpha = lw.alpha;
    w.v_max = lw.v_max;
  }
}

void lab_measure(const Sample& sample, const LabReference& ref, int stage, LabSeries& out) {
  const System& s = sample.system;
  const Vec3 L = box_size(s);
  const double V = L.x * L.y * L.z;
  const Measures m = measure(s, V);

  // Love-Weber over the ball-ball contacts and bonds (measure()) plus the wall contacts, each
  // with the branch vector from the ball centre to its contact point, d = dist n, and the wall's
  // normal force kn delta n on the ball: sigma += (1/V) dist kn delta n (x) n. In static
  // equilibrium the sum then equals the boundary traction average (1/V) sum x_c (x) f_c exactly
  // (Christoffersen et al. 1981); without the wall terms it falls short by about d / L. Wall
  // friction is left out of this term (smooth walls are the laboratory default).
  std::array<double, 6> lw = m.stress;
  for (const Wall& w : s.walls) {
    const Vec3 n = w.normal;
    for (std::size_t b = 0; b < s.balls.size(); ++b) {
      const double dist = dot(s.balls.x[b] - w.point, n);
      const double delta = s.balls.r[b] - dist;
      if (delta <= 0) continue;
      const double c = dist * w.kn * delta / V;
      lw[0] += c * n.x * n.x;
      lw[1] += c * n.y * n.y;
      lw[2] += c * n.z * n.z;
      lw[3] += c * n.y * n.z;
      lw[4] += c * n.x * n.z;
      lw[5] += c * n.x * n.y;
    }
  }

  // Wall stresses: each axis the mean of its two walls (force / current face area).
  const auto& ws = s.wall_states();
  auto wall = [&](int k) { return k < int(ws.size()) ? ws[std::size_t(k)].stress : 0.0; };
  const double sx = 0.5 * (wall(XLo) + wall(XHi));
  const double sy = 0.5 * (wall(YLo) + wall(YHi));
  const double sz = 0.5 * (wall(ZLo) + wall(ZHi));
  const double p = (sx + sy + sz) / 3.0, q = sz - 0.5 * (sx + sy);
  // Natural strains of the box edges, compression positive.
  const double ex = std::log(ref.length0.x / L.x), ey = std::log(ref.length0.y / L.y),
               ez = std::log(ref.length0.z / L.z);
  const bool x_major = sx >= sy;

  double solid = 0, mass = 0;
  for (std::size_t b = 0; b < s.balls.size(); ++b) {
    solid += 4.0 / 3.0 * std::numbers::pi * s.balls.r[b] * s.balls.r[b] * s.balls.r[b];
    mass += s.balls.m[b];
  }
  // Inertial number I = eps_dot D sqrt(rho / p) (GDR MiDi 2004; da Cruz et al. 2005) with the
  // fastest edge strain rate from the wall velocities, D the grain diameter and rho the
  // inertial density of the balls (scaled masses where density scaling is on, since those are
  // the masses that move). I < 1e-3 is the usual quasi-static bound.
  double rate = 0;
  if (s.walls.size() == 6)
    for (int a = 0; a < 3; ++a) {
      const double v =
          s.walls[std::size_t(2 * a + 1)].velocity[a] - s.walls[std::size_t(2 * a)].velocity[a];
      rate = std::max(rate, std::abs(v) / L[a]);
    }
  const double rho = solid > 0 ? mass / solid : 0.0;
  const double inertial = p > 0 ? rate * sample.grain_diameter * std::sqrt(rho / p)
                                : std::numeric_limits<double>::infinity();

  const double n_bonds = double(s.bonds.size());
  const double broken = n_bonds - double(s.bonds.n_intact());
  double work = 0;
  for (const auto& w : ws)
    work += w.work;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double row[kLabColumns.size()] = {double(s.step_count()),
                                          s.time(),
                                          s.dt(),
                                          double(stage),
                                          p,
                                          q,
                                          sz,
                                          x_major ? sx : sy,
                                          x_major ? sy : sx,
                                          sz,
                                          0.5 * (sx + sy),
                                          sz != 0 ? 0.5 * (sx + sy) / sz : nan,
                                          ez,
                                          x_major ? ex : ey,
                                          x_major ? ey : ex,
                                          ex + ey + ez,
                                          2.0 / 3.0 * (ez - 0.5 * (ex + ey)),
                                          macro_void_ratio(sample),
                                          V / solid - 1.0,
                                          n_bonds > 0 ? broken / n_bonds : 0.0,
                                          broken,
                                          m.coordination,
                                          double(m.n_contacts),
                                          m.unbalanced,
                                          m.kinetic_energy,
                                          inertial,
                                          (lw[0] + lw[1] + lw[2]) / 3.0,
                                          lw[2] - 0.5 * (lw[0] + lw[1]),
                                          work};
  for (std::size_t c = 0; c < kLabColumns.size(); ++c)
    out.col[c].push_back(row[c]);
  out.sigma.insert(out.sigma.end(), lw.begin(), lw.end());
  for (int k = 0; k < 6; ++k)
    out.sigma_wall.push_back(wall(k));
}

} // namespace clastic::dem
