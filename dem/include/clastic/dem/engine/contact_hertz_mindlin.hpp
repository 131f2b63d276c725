// Hertz-Mindlin contact (no-slip Mindlin), one law of the contact-law slot (contact_law.hpp):
// the Hertz model of PFC (Itasca PFC3D manual, "Hertz contact model") and of LAMMPS pair
// granular `hertz/material` with `mindlin/force` tangential history and `tsuji` damping.
//
// Identical balls of Young's modulus E and Poisson ratio nu: E* = E / (2 (1 - nu^2)),
// G* = E / (4 (2 - nu) (1 + nu)) (Johnson 1985, Contact Mechanics, sec. 4.2 and 7.2). With
// R* = r_i r_j / (r_i + r_j) (a wall: R* = r_b, the wall of the balls' material, infinite radius
// and mass), overlap delta and contact radius a = sqrt(R* delta):
//   F_n = 4/3 E* a delta - eta_n v_n,  eta_n = alpha(e) sqrt(m* 4/3 E* a)   (Tsuji et al. 1992)
//   k_t = 8 G* a;  F_s += -k_t v_t dt, rotated into the contact plane; |F_s| <= mu |F_n|
// The elastic part is 4/3 E* sqrt(R*) delta^1.5 (Hertz 1882). The damping is Tsuji's: with it
// the restitution depends on alpha only (not on the impact speed); alpha(e) is found here by
// solving the dimensionless impact x'' = -x^1.5 - alpha x^0.25 x' (x(0) = 0, x'(0) = 1) for the
// declared e (bisection, RK4), instead of Tsuji's fitted curve. No tangential dashpot.
// The tangential history is the elastic shear force itself, incremented as PFC's Hertz model
// does (no rescaling when the overlap changes: LAMMPS `mindlin/force`, not
// `mindlin_rescale/force`). Tangent stiffnesses for the critical time step: 2 E* a normal,
// 8 G* a tangential. A ball without contacts counts one contact with an equal ball at the
// reference overlap delta = r / 100 (k = 2 E* r sqrt(1/200)).
// Relative velocity, torques and the pair symmetry as in contact_linear.hpp.
#pragma once

#include "clastic/dem/engine/contact_batch.hpp"
#include "clastic/dem/engine/walls.hpp"

#include "clastic/core/params.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace clastic::dem {

struct HertzMindlinContact {
  static constexpr const char* kName = "hertz_mindlin";
  static constexpr bool kReducedRadius = true; // the batch kernel reads ContactBatch::rr

  double young = 0;       ///< Young's modulus of the balls [Pa]
  double poisson = 0;     ///< Poisson ratio [-]
  double restitution = 1; ///< normal coefficient of restitution [-] (1: no damping)
  double friction = 0;    ///< Coulomb friction coefficient [-]
  // Derived by make(): 4/3 E*, 8 G*, alpha(e) sqrt(4/3 E*).
  double kh = 0, kg = 0, cd = 0;

  [[nodiscard]] static std::vector<ParamSpec> param_specs();
  [[nodiscard]] static HertzMindlinContact from_params(const ParamValues& v);
  [[nodiscard]] static HertzMindlinContact make(double young, double poisson, double restitution,
                                                double friction);
  [[nodiscard]] std::string problem() const;
  [[nodiscard]] bool tangential() const { return friction > 0; }
  [[nodiscard]] bool viscous() const { return restitution < 1; }
  /// Tsuji's damping coefficient alpha for a restitution e (0 < e <= 1).
  [[nodiscard]] static double damping_for_restitution(double e);

  template <bool Viscous, bool Tangential, bool Energy>
  bool pair(const Vec3& d, double ri, double rj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
            const Vec3& wj, double meff, double dt, Vec3& shear, ContactForce& out) const;
  template <bool Viscous, bool Tangential> void batch(double dt, int m, ContactBatch& b) const;
  /// The law of a (wall, ball) contact: the balls' material, the wall's friction.
  [[nodiscard]] HertzMindlinContact wall(const Wall& w) const {
    HertzMindlinContact l = *this;
    l.friction = w.friction;
    return l;
  }
  [[nodiscard]] WallContactForce wall_contact(double delta, const Vec3& n, double rb, double mb,
                                              const Vec3& vr, const Vec3& wb, double dt,
                                              Vec3& shear) const;
  [[nodiscard]] double elastic_normal(double delta, double rstar) const {
    return kh * std::sqrt(rstar * delta) * delta;
  }
  [[nodiscard]] Vec3 elastic_force(double delta, double rstar, const Vec3& n,
                                   const Vec3& shear) const {
    Vec3 f = elastic_normal(delta, rstar) * n;
    if (tangential()) f += shear;
    return f;
  }
  /// 8/15 E* sqrt(R*) delta^2.5 (+ |F_s|^2 / (2 k_t)).
  void add_strain_energy(double& acc, double delta, double rstar, const Vec3& shear,
                         bool with_tangential) const {
    acc += 0.4 * elastic_normal(delta, rstar) * delta;
    if (with_tangential && delta > 0)
      acc += dot(shear, shear) / (2 * tangential_stiffness(delta, rstar));
  }
  [[nodiscard]] double normal_stiffness(double delta, double rstar) const {
    return 1.5 * kh * std::sqrt(rstar * std::max(delta, 0.0));
  }
  [[nodiscard]] double tangential_stiffness(double delta, double rstar) const {
    return kg * std::sqrt(rstar * std::max(delta, 0.0));
  }
  [[nodiscard]] double free_stiffness(double r) const {
    return normal_stiffness(0.01 * r, 0.5 * r);
  }
  [[nodiscard]] double free_shear_stiffness(double r) const {
    return tangential_stiffness(0.01 * r, 0.5 * r);
  }
  /// The law of Young's modulus E x f, both stiffnesses scaled by f (a preparation's ramp).
  [[nodiscard]] HertzMindlinContact with_stiffness_factor(double f) const {
    return make(young * f, poisson, restitution, friction);
  }
  [[nodiscard]] HertzMindlinContact with_friction(double f) const {
    HertzMindlinContact l = *this;
    l.friction = f;
    return l;
  }
  /// No tangential force: friction zero (the Mindlin stiffness follows the material).
  [[nodiscard]] HertzMindlinContact without_tangential() const { return with_friction(0); }
  /// The Hertz dashpot lives on the overlap; a bonded pair has none.
  [[nodiscard]] Vec3 bond_dashpot(double, double, const Vec3&, const Vec3&) const { return {}; }
  /// The history is the elastic shear force: the bond's -ks_bond us.
  [[nodiscard]] Vec3 history_from_bond(const Vec3& us, double ks_bond, double, double) const {
    return -ks_bond * us;
  }
};

inline HertzMindlinContact HertzMindlinContact::make(double young, double poisson,
                                                     double restitution, double friction) {
  HertzMindlinContact l;
  l.young = young, l.poisson = poisson, l.restitution = restitution, l.friction = friction;
  const double estar = young / (2 * (1 - poisson * poisson));
  const double gstar = young / (4 * (2 - poisson) * (1 + poisson));
  l.kh = 4.0 / 3.0 * estar;
  l.kg = 8 * gstar;
  l.cd = restitution > 0 && restitution < 1 ? damping_for_restitution(restitution) * std::sqrt(l.kh)
                                            : 0.0;
  return l;
}

inline std::vector<ParamSpec> HertzMindlinContact::param_specs() {
  return {
      real("young_modulus", "Pa", 0.0, 0.0, 1e30,
           "Young's modulus of the balls (law hertz_mindlin; required there, > 0)"),
      real("poisson_ratio", "-", 0.25, 0.0, 0.5, "Poisson ratio of the balls (law hertz_mindlin)",
           false, true),
      real("restitution", "-", 1.0, 0.0, 1.0,
           "normal coefficient of restitution, Tsuji damping (law hertz_mindlin; 1: none)", true,
           false),
  };
}

inline HertzMindlinContact HertzMindlinContact::from_params(const ParamValues& v) {
  v.require(v.real("young_modulus") > 0, "young_modulus", "required parameter is missing",
            "(0, inf) for law hertz_mindlin");
  return make(v.real("young_modulus"), v.real("poisson_ratio"), v.real("restitution"),
              v.real("friction"));
}

inline std::string HertzMindlinContact::problem() const {
  if (!(young > 0)) return "hertz_mindlin contact: young_modulus must be > 0";
  if (!(poisson >= 0 && poisson < 0.5))
    return "hertz_mindlin contact: poisson_ratio must be in [0, 0.5)";
  if (!(restitution > 0 && restitution <= 1))
    return "hertz_mindlin contact: restitution must be in (0, 1]";
  if (!(friction >= 0)) return "hertz_mindlin contact: friction must be >= 0";
  return {};
}

inline double HertzMindlinContact::damping_for_restitution(double e) {
  if (e >= 1) return 0;
  // Restitution of x'' = -x^1.5 - alpha x^0.25 x' from x = 0, x' = 1 until x returns to 0
  // (RK4, step 1e-3 of a contact lasting about 3.2; the exit speed interpolated in the last
  // step): decreasing in alpha.
  const auto restitution_of = [](double alpha) {
    const auto acc = [alpha](double x, double v) {
      const double xp = x > 0 ? x : 0.0;
      return -xp * std::sqrt(xp) - alpha * std::sqrt(std::sqrt(xp)) * v;
    };
    const double h = 1e-3;
    double x = 0, v = 1;
    for (int s = 0; s < 100000; ++s) {
      const double k1x = v, k1v = acc(x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
      const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      if (s > 0 && xn <= 0) {
        const double w = x / (x - xn);
        return -(v + w * (vn - v));
      }
      x = xn, v = vn;
    }
    return 0.0;
  };
  double lo = 0, hi = 1;
  while (restitution_of(hi) > e)
    hi *= 2;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_of(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

template <bool Viscous, bool Tangential, bool Energy>
inline bool HertzMindlinContact::pair(const Vec3& d, double ri, double rj, const Vec3& vi,
                                      const Vec3& vj, const Vec3& wi, const Vec3& wj, double meff,
                                      double dt, Vec3& shear, ContactForce& out) const {
  const double rsum = ri + rj;
  const double r2 = dot(d, d);
  if (r2 >= rsum * rsum) {
    if constexpr (Tangential) shear = {};
    return false;
  }
  const double r = std::sqrt(r2);
  const Vec3 n = d * (1.0 / r);
  const Vec3 vr = vi - vj;
  const double vn = dot(vr, n);
  const double rstar = ri * rj / rsum;
  const double delta = rsum - r;
  const double a = std::sqrt(rstar * delta);
  double fn = (kh * a) * delta;
  if constexpr (Viscous) {
    const double eta = cd * std::sqrt(meff * a);
    fn = fn - eta * vn;
    if constexpr (Energy) out.visc_work = eta * vn * vn * dt;
  }
  out.fn = fn;
  out.f = fn * n;
  if constexpr (Tangential) {
    const Vec3 vt = tangential_velocity(vr, vn, n, ri * wi + rj * wj);
    const double kt = kg * a;
    [[maybe_unused]] const double e_before = Energy ? dot(shear, shear) / (2 * kt) : 0.0;
    shear += (-(kt * dt)) * vt;
    shear -= dot(shear, n) * n;
    const double ft2 = dot(shear, shear);
    const double fmax = friction * std::abs(fn);
    if (ft2 > fmax * fmax) {
      shear = (fmax / std::sqrt(ft2)) * shear;
      if constexpr (Energy)
        out.slip_work = -dot(shear, vt) * dt - (dot(shear, shear) / (2 * kt) - e_before);
    }
    out.f += shear;
    out.nxft = cross(n, shear);
  }
  return true;
}

// pair() over the first m contacts of a batch, every one touching, without energy terms: the
// same IEEE operations in the same order per lane (bitwise the scalar kernel; the library is
// built with -ffp-contract=off; test ContactHertzMindlin.BatchEqualsScalarBitwise).
template <bool Viscous, bool Tangential>
inline void HertzMindlinContact::batch(double dt, int m, ContactBatch& b) const {
  const double kh_ = kh, kg_ = kg, cd_ = cd, mu_ = friction;
#pragma omp simd
  for (int k = 0; k < m; ++k) {
    const double dx = b.dx[k], dy = b.dy[k], dz = b.dz[k];
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double r = std::sqrt(r2);
    const double inv = 1.0 / r;
    const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
    const double vx = b.vx[k], vy = b.vy[k], vz = b.vz[k];
    const double vn = vx * nx + vy * ny + vz * nz;
    const double delta = b.rs[k] - r;
    const double a = std::sqrt(b.rr[k] * delta);
    double fn = (kh_ * a) * delta;
    if constexpr (Viscous) fn = fn - (cd_ * std::sqrt(b.meff[k] * a)) * vn;
    double fx = fn * nx, fy = fn * ny, fz = fn * nz;
    double tx = 0, ty = 0, tz = 0;
    if constexpr (Tangential) {
      const double wx = b.wx[k], wy = b.wy[k], wz = b.wz[k];
      const double vtx = (vx - vn * nx) + (ny * wz - nz * wy);
      const double vty = (vy - vn * ny) + (nz * wx - nx * wz);
      const double vtz = (vz - vn * nz) + (nx * wy - ny * wx);
      const double c = -((kg_ * a) * dt);
      double ux = b.ux[k] + c * vtx, uy = b.uy[k] + c * vty, uz = b.uz[k] + c * vtz;
      const double un = ux * nx + uy * ny + uz * nz;
      ux = ux - un * nx, uy = uy - un * ny, uz = uz - un * nz;
      const double ft2 = ux * ux + uy * uy + uz * uz;
      const double fmax = mu_ * std::abs(fn);
      const bool slip = ft2 > fmax * fmax;
      const double s = fmax / std::sqrt(slip ? ft2 : 1.0);
      ux = slip ? s * ux : ux;
      uy = slip ? s * uy : uy;
      uz = slip ? s * uz : uz;
      b.ux[k] = ux, b.uy[k] = uy, b.uz[k] = uz;
      fx = fx + ux, fy = fy + uy, fz = fz + uz;
      tx = ny * uz - nz * uy, ty = nz * ux - nx * uz, tz = nx * uy - ny * ux;
    }
    b.fx[k] = fx, b.fy[k] = fy, b.fz[k] = fz;
    b.tx[k] = tx, b.ty[k] = ty, b.tz[k] = tz;
  }
}

inline WallContactForce HertzMindlinContact::wall_contact(double delta, const Vec3& n, double rb,
                                                          double mb, const Vec3& vr, const Vec3& wb,
                                                          double dt, Vec3& shear) const {
  // The pair kernel with the wall as a ball of infinite radius and mass: R* = r_b, m* = m_b,
  // r_j w_j = 0.
  const double a = std::sqrt(rb * delta);
  const double vn = dot(vr, n);
  double fn = (kh * a) * delta;
  if (viscous()) fn = fn - (cd * std::sqrt(mb * a)) * vn;
  WallContactForce out;
  out.f = fn * n;
  if (tangential()) {
    const Vec3 vt = tangential_velocity(vr, vn, n, rb * wb);
    shear += (-((kg * a) * dt)) * vt;
    shear -= dot(shear, n) * n;
    const double ft2 = dot(shear, shear), fmax = friction * std::abs(fn);
    if (ft2 > fmax * fmax) shear = (fmax / std::sqrt(ft2)) * shear;
    out.f += shear;
    out.ft = shear;
  }
  return out;
}

} // namespace clastic::dem
