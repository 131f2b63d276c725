#include "clastic/dem/engine/measures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace clastic::dem {

Measures measure(const System& s, double volume) {
  Measures m;
  const auto& p = s.balls;
  const auto& pairs = s.pairs();
  const auto& jf = s.pair_reaction();
  const auto& law = s.contact_law();
  m.volume = volume > 0 ? volume : s.box.volume();
  double sum_fc = 0;
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const Vec3 d = s.pair_separation(q);
    const double rs = p.r[pairs.i[q]] + p.r[pairs.j[q]];
    if (dot(d, d) >= rs * rs) continue;
    const Vec3 f = -jf[q].f;
    ++m.n_contacts;
    m.stress[0] += d.x * f.x;
    m.stress[1] += d.y * f.y;
    m.stress[2] += d.z * f.z;
    m.stress[3] += 0.5 * (d.y * f.z + d.z * f.y);
    m.stress[4] += 0.5 * (d.x * f.z + d.z * f.x);
    m.stress[5] += 0.5 * (d.x * f.y + d.y * f.x);
    sum_fc += norm(f);
    const double delta = rs - norm(d);
    const double ri = p.r[pairs.i[q]], rj = p.r[pairs.j[q]];
    std::visit(
        [&](const auto& l) {
          l.add_strain_energy(m.strain_energy, delta, ri * rj / (ri + rj), s.shear_history()[q],
                              s.effects().tangential);
        },
        law);
  }
  // Bonds carry force too (bonded pairs are not in the pair list): the same Love-Weber term
  // d_a F_b, d the bond's nearest-image separation as in the bond pass, F the force its slot
  // applied to ball i (zero for a broken bond, except the contact force of a bond that broke
  // in shear while compressed, on its step of breaking).
  const auto& bonds = s.bonds;
  const auto& bf = s.bond_forces();
  const Vec3 len = s.box.length();
  for (std::size_t k = 0; k < bonds.size() && k < bf.size(); ++k) {
    if (bf[k].f == Vec3{}) continue;
    Vec3 d = p.x[bonds.i[k]] - p.x[bonds.j[k]];
    for (int a = 0; a < 3; ++a)
      if (s.box.periodic[a]) d[a] -= len[a] * std::nearbyint(d[a] / len[a]);
    const Vec3 f = bf[k].f;
    if (bonds.alive[k]) {
      const double stretch = bonds.d0[k] - norm(d);
      m.bond_energy +=
          0.5 * bonds.kn[k] * stretch * stretch + 0.5 * bonds.ks[k] * dot(bonds.us[k], bonds.us[k]);
    }
    m.stress[0] += d.x * f.x;
    m.stress[1] += d.y * f.y;
    m.stress[2] += d.z * f.z;
    m.stress[3] += 0.5 * (d.y * f.z + d.z * f.y);
    m.stress[4] += 0.5 * (d.x * f.z + d.z * f.x);
    m.stress[5] += 0.5 * (d.x * f.y + d.y * f.x);
  }
  for (auto& c : m.stress)
    c /= m.volume;
  if (!s.walls.empty()) {
    m.stress_walls = s.wall_virial();
    for (auto& c : m.stress_walls)
      c /= m.volume;
  }
  m.pressure = (m.stress[0] + m.stress[1] + m.stress[2]) / 3.0;
  double solid = 0, sum_fb = 0;
  for (std::size_t b = 0; b < p.size(); ++b) {
    const Vec3 v = p.v[b], w = p.w[b];
    m.kinetic_energy += 0.5 * p.m[b] * dot(v, v) + 0.5 * (1.0 / p.inv_i[b]) * dot(w, w);
    m.stress_kinetic[0] += p.m[b] * v.x * v.x;
    m.stress_kinetic[1] += p.m[b] * v.y * v.y;
    m.stress_kinetic[2] += p.m[b] * v.z * v.z;
    m.stress_kinetic[3] += p.m[b] * v.y * v.z;
    m.stress_kinetic[4] += p.m[b] * v.x * v.z;
    m.stress_kinetic[5] += p.m[b] * v.x * v.y;
    solid += 4.0 / 3.0 * std::numbers::pi * p.r[b] * p.r[b] * p.r[b];
    sum_fb += norm(p.f[b]);
  }
  for (auto& c : m.stress_kinetic)
    c /= m.volume;
  m.coordination = p.size() ? 2.0 * double(m.n_contacts) / double(p.size()) : 0.0;
  m.porosity = 1.0 - solid / m.volume;
  // Unbalanced force ratio (Itasca): mean resultant ball force over mean contact force.
  if (m.n_contacts > 0 && p.size() > 0)
    m.unbalanced = (sum_fb / double(p.size())) / (sum_fc / double(m.n_contacts));
  return m;
}

Vec3 walled_extent(const System& s) {
  Vec3 len = s.box.length();
  for (int a = 0; a < 3; ++a) {
    // Lower walls face +e_a (the sample on their + side), upper walls face -e_a.
    double lo = -1e300, hi = 1e300;
    for (const Wall& w : s.walls) {
      if (std::abs(std::abs(w.normal[a]) - 1.0) > 1e-12) continue;
      if (w.normal[a] > 0)
        lo = std::max(lo, w.point[a]);
      else
        hi = std::min(hi, w.point[a]);
    }
    if (lo > -1e300 && hi < 1e300 && hi > lo) len[a] = hi - lo;
  }
  return len;
}

double walled_volume(const System& s) {
  const Vec3 len = walled_extent(s);
  return len.x * len.y * len.z;
}

double wall_face_area(const System& s, std::size_t w) {
  const Vec3 n = s.walls[w].normal;
  const Vec3 len = walled_extent(s);
  for (int a = 0; a < 3; ++a)
    if (std::abs(std::abs(n[a]) - 1.0) <= 1e-12) return len.x * len.y * len.z / len[a];
  return s.walls[w].area;
}

double normal_stress(const std::array<double, 6>& g, const Vec3& n) {
  return g[0] * n.x * n.x + g[1] * n.y * n.y + g[2] * n.z * n.z +
         2 * (g[3] * n.y * n.z + g[4] * n.x * n.z + g[5] * n.x * n.y);
}

} // namespace clastic::dem
