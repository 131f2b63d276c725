// The PFC linear contact model, one law of the contact-law slot (contact_law.hpp), as stateless
// kernels (style guide point 2): a normal spring with
// optional viscous dashpot, and an incremental tangential spring with optional dashpot and a
// Coulomb limit. The same law as LAMMPS pair gran/hooke/history (Brilliantov et al. 1996 form
// with the Cundall & Strack 1979 tangential spring), which the granular20k benchmark uses.
//
// With n the unit vector from j to i, overlap delta = r_i + r_j - |d|, relative velocity at the
// contact point v = (v_i - v_j) + n x (r_i w_i + r_j w_j) (rigid-body kinematics):
//   F_n  = (kn delta - m_eff gamma_n (v . n)) n         (no clamp: may pull while separating)
//   u_s += v_t dt, then u_s -= (u_s . n) n              (rotated into the contact plane)
//   F_t  = -ks u_s - m_eff gamma_t v_t,  |F_t| <= mu |F_n|; on slip the spring is rescaled so
//          that F_t sits on the limit (u_s = s (u_s + m_eff gamma_t v_t / ks) - m_eff gamma_t
//          v_t / ks, s = mu |F_n| / |F_t|).
// Force on i is F_n + F_t, on j its opposite; torques -r_i n x F_t on i, -r_j n x F_t on j.
// The kernel is symmetric in the pair: swapping i and j flips d, n, v and F (tested).
//
// Everything the engine needs of the law is here: the scalar kernel linear_contact<Viscous,
// Tangential, Energy>, the SIMD batch kernel linear_contact_batch (bitwise the scalar one), the
// (wall, ball) form with the wall's own kn, ks, friction (walls.cpp), the stiffness the critical
// time step and the cell servo read, the strain energy, and the bond-to-contact hand-over.
#pragma once

#include "clastic/dem/engine/contact_batch.hpp"
#include "clastic/dem/engine/walls.hpp"

#include "clastic/core/params.hpp"

#include <cmath>
#include <string>

namespace clastic::dem {

struct LinearContact {
  static constexpr const char* kName = "linear";
  static constexpr bool kReducedRadius = false; // the batch kernel reads no ContactBatch::rr

  double kn = 0;       ///< normal stiffness [N/m]
  double ks = 0;       ///< tangential (shear) stiffness [N/m] (scene key contact.ks)
  double gamma_n = 0;  ///< normal viscous damping rate [1/s], force m_eff gamma_n v_n
  double gamma_t = 0;  ///< tangential viscous damping rate [1/s]
  double friction = 0; ///< Coulomb friction coefficient [-]

  /// Its parameters in a contact table (contact_law.hpp; `law` and `friction` are shared), and the
  /// law they declare (relations checked, naming the key).
  [[nodiscard]] static std::vector<ParamSpec> param_specs();
  [[nodiscard]] static LinearContact from_params(const ParamValues& v);
  /// What is wrong with the parameters (empty when they can be used).
  [[nodiscard]] std::string problem() const;
  [[nodiscard]] bool tangential() const { return friction > 0 && ks > 0; }
  [[nodiscard]] bool viscous() const { return gamma_n > 0 || gamma_t > 0; }
  /// Scalar kernel: linear_contact().
  template <bool Viscous, bool Tangential, bool Energy>
  bool pair(const Vec3& d, double ri, double rj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
            const Vec3& wj, double meff, double dt, Vec3& shear, ContactForce& out) const;
  /// Batch kernel: linear_contact_batch().
  template <bool Viscous, bool Tangential> void batch(double dt, int m, ContactBatch& b) const;
  /// The law of a (wall, ball) contact: the wall's own kn, ks and friction, no dashpots.
  [[nodiscard]] LinearContact wall(const Wall& w) const {
    return {w.kn, w.ks, 0.0, 0.0, w.friction};
  }
  /// A wall law's force on a ball of radius rb, mass mb at overlap delta > 0, n the wall's
  /// normal, vr = v_b - v_wall: kn delta n plus the incremental shear spring with Coulomb limit
  /// (the wall's shear history u_s updated).
  [[nodiscard]] WallContactForce wall_contact(double delta, const Vec3& n, double rb, double mb,
                                              const Vec3& vr, const Vec3& wb, double dt,
                                              Vec3& shear) const;
  /// Elastic force of a contact from its overlap and history (the stored history is already
  /// within the Coulomb limit): kn delta n - ks u_s.
  [[nodiscard]] Vec3 elastic_force(double delta, double, const Vec3& n, const Vec3& shear) const {
    Vec3 f = (kn * delta) * n;
    if (tangential()) f += -ks * shear;
    return f;
  }
  /// Adds the contact's strain energy 0.5 kn delta^2 (+ 0.5 ks |u_s|^2 with tangential forces).
  void add_strain_energy(double& acc, double delta, double, const Vec3& shear,
                         bool with_tangential) const {
    acc += 0.5 * kn * delta * delta;
    if (with_tangential) acc += 0.5 * ks * dot(shear, shear);
  }
  /// Tangent normal and tangential stiffness at overlap delta, reduced radius rstar (critical
  /// time step, cell servo).
  [[nodiscard]] double normal_stiffness(double, double) const { return kn; }
  [[nodiscard]] double tangential_stiffness(double, double) const { return ks; }
  /// The stiffness a ball of radius r without contacts counts (it will collide): kn.
  [[nodiscard]] double free_stiffness(double) const { return kn; }
  /// Its shear counterpart: ks.
  [[nodiscard]] double free_shear_stiffness(double) const { return ks; }
  /// The law with its normal stiffness kn x f (a preparation's stiffness ramp, sample_prepare.cpp).
  [[nodiscard]] LinearContact with_stiffness_factor(double f) const {
    LinearContact l = *this;
    l.kn *= f;
    return l;
  }
  /// The law with friction coefficient f.
  [[nodiscard]] LinearContact with_friction(double f) const {
    LinearContact l = *this;
    l.friction = f;
    return l;
  }
  /// The law without tangential force: shear stiffness and friction zero (the seed paper's
  /// preparation law).
  [[nodiscard]] LinearContact without_tangential() const {
    LinearContact l = *this;
    l.ks = 0;
    l.friction = 0;
    return l;
  }
  /// Dashpot force on i of a bonded pair (PFC applies viscous damping at every contact).
  [[nodiscard]] Vec3 bond_dashpot(double meff, double vn, const Vec3& n, const Vec3& vt) const {
    return -(meff * gamma_n * vn) * n - (meff * gamma_t) * vt;
  }
  /// Shear history of a contact that inherits a shear-broken bond's elastic shear force
  /// -ks_bond us (us already limited to mu F_n), at overlap delta: the same force under this
  /// law's stiffness.
  [[nodiscard]] Vec3 history_from_bond(const Vec3& us, double ks_bond, double, double) const {
    return ks > 0 ? (ks_bond / ks) * us : us;
  }
};

/// Evaluate the contact of a pair with separation d = x_i - x_j (image included).
/// Returns false (and clears the history) when the balls do not touch.
template <bool Viscous, bool Tangential, bool Energy = false>
inline bool linear_contact(const LinearContact& law, const Vec3& d, double ri, double rj,
                           const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
                           double meff, double dt, Vec3& shear, ContactForce& out) {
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
  double fn = law.kn * (rsum - r);
  if constexpr (Viscous) fn -= meff * law.gamma_n * vn;
  out.fn = fn;
  out.f = fn * n;
  if constexpr (Energy && Viscous) out.visc_work = meff * law.gamma_n * vn * vn * dt;
  if constexpr (Tangential) {
    const Vec3 vt = tangential_velocity(vr, vn, n, ri * wi + rj * wj);
    [[maybe_unused]] const double e_before = Energy ? 0.5 * law.ks * dot(shear, shear) : 0.0;
    shear += dt * vt;
    shear -= dot(shear, n) * n;
    Vec3 ft = -law.ks * shear;
    if constexpr (Viscous) ft -= (meff * law.gamma_t) * vt;
    const double ft2 = dot(ft, ft);
    const double fmax = law.friction * std::abs(fn);
    if (ft2 > fmax * fmax) {
      const double s = fmax / std::sqrt(ft2);
      if constexpr (Viscous) {
        const Vec3 c = (meff * law.gamma_t / law.ks) * vt;
        shear = s * (shear + c) - c;
      } else {
        shear = s * shear;
      }
      ft = s * ft;
      // While sliding, the work of the tangential force on the contact, less what the spring
      // stores, is dissipated by friction (the dashpot's share is not separable then).
      if constexpr (Energy)
        out.slip_work = -dot(ft, vt) * dt - (0.5 * law.ks * dot(shear, shear) - e_before);
    } else if constexpr (Energy && Viscous) {
      out.visc_work += meff * law.gamma_t * dot(vt, vt) * dt;
    }
    out.f += ft;
    out.nxft = cross(n, ft);
  }
  return true;
}

/// linear_contact() over the first m contacts of a batch, every one of them touching
/// (|d| < r_i + r_j), without energy terms. Branch-free: the Coulomb test selects per lane, so
/// the loop runs in SIMD lanes. Every lane performs the same IEEE operations in the same order
/// as linear_contact(), so the results are bitwise those of the scalar kernel (the library is
/// built with -ffp-contract=off; test EngineContactBatch.*).
template <bool Viscous, bool Tangential>
inline void linear_contact_batch(const LinearContact& law, double dt, int m, ContactBatch& b) {
  const double kn = law.kn, mks = -law.ks, gn = law.gamma_n, gt = law.gamma_t, ks = law.ks;
  const double mu = law.friction;
#pragma omp simd
  for (int k = 0; k < m; ++k) {
    const double dx = b.dx[k], dy = b.dy[k], dz = b.dz[k];
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double r = std::sqrt(r2);
    const double inv = 1.0 / r;
    const double nx = inv * dx, ny = inv * dy, nz = inv * dz;
    const double vx = b.vx[k], vy = b.vy[k], vz = b.vz[k];
    const double vn = vx * nx + vy * ny + vz * nz;
    double fn = kn * (b.rs[k] - r);
    if constexpr (Viscous) fn = fn - (b.meff[k] * gn) * vn;
    double fx = fn * nx, fy = fn * ny, fz = fn * nz;
    double tx = 0, ty = 0, tz = 0;
    if constexpr (Tangential) {
      const double wx = b.wx[k], wy = b.wy[k], wz = b.wz[k];
      // v_t = (v_r - v_n n) + n x (r_i w_i + r_j w_j)
      const double vtx = (vx - vn * nx) + (ny * wz - nz * wy);
      const double vty = (vy - vn * ny) + (nz * wx - nx * wz);
      const double vtz = (vz - vn * nz) + (nx * wy - ny * wx);
      double ux = b.ux[k] + dt * vtx, uy = b.uy[k] + dt * vty, uz = b.uz[k] + dt * vtz;
      const double un = ux * nx + uy * ny + uz * nz;
      ux = ux - un * nx, uy = uy - un * ny, uz = uz - un * nz;
      double ftx = mks * ux, fty = mks * uy, ftz = mks * uz;
      if constexpr (Viscous) {
        const double c = b.meff[k] * gt;
        ftx = ftx - c * vtx, fty = fty - c * vty, ftz = ftz - c * vtz;
      }
      const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
      const double fmax = mu * std::abs(fn);
      const bool slip = ft2 > fmax * fmax;
      // Coulomb limit: rescale the spring so that F_t sits on mu |F_n| (see linear_contact).
      const double s = fmax / std::sqrt(slip ? ft2 : 1.0);
      if constexpr (Viscous) {
        const double c = b.meff[k] * gt / ks;
        const double cx = c * vtx, cy = c * vty, cz = c * vtz;
        ux = slip ? s * (ux + cx) - cx : ux;
        uy = slip ? s * (uy + cy) - cy : uy;
        uz = slip ? s * (uz + cz) - cz : uz;
      } else {
        ux = slip ? s * ux : ux;
        uy = slip ? s * uy : uy;
        uz = slip ? s * uz : uz;
      }
      ftx = slip ? s * ftx : ftx;
      fty = slip ? s * fty : fty;
      ftz = slip ? s * ftz : ftz;
      b.ux[k] = ux, b.uy[k] = uy, b.uz[k] = uz;
      fx = fx + ftx, fy = fy + fty, fz = fz + ftz;
      tx = ny * ftz - nz * fty, ty = nz * ftx - nx * ftz, tz = nx * fty - ny * ftx;
    }
    b.fx[k] = fx, b.fy[k] = fy, b.fz[k] = fz;
    b.tx[k] = tx, b.ty[k] = ty, b.tz[k] = tz;
  }
}

inline std::vector<ParamSpec> LinearContact::param_specs() {
  return {
      real("kn", "N/m", 0.0, 0.0, 1e30, "normal stiffness (law linear; required there, > 0)"),
      real("ks", "N/m", 0.0, 0.0, 1e30,
           "shear (tangential) stiffness (law linear; 0: no tangential force)"),
      real("gamma_n", "1/s", 0.0, 0.0, 1e30,
           "normal viscous damping rate, force m_eff gamma_n v_n (law linear)"),
      real("gamma_t", "1/s", 0.0, 0.0, 1e30, "tangential viscous damping rate (law linear)"),
  };
}

inline LinearContact LinearContact::from_params(const ParamValues& v) {
  v.require(v.real("kn") > 0, "kn", "required parameter is missing", "(0, inf) for law linear");
  v.require(!(v.real("friction") > 0) || v.real("ks") > 0, "friction",
            "friction needs a tangential stiffness", "ks > 0 (contact.ks)");
  return {v.real("kn"), v.real("ks"), v.real("gamma_n"), v.real("gamma_t"), v.real("friction")};
}

inline std::string LinearContact::problem() const {
  if (!(kn > 0)) return "linear contact: kn must be > 0";
  if (friction > 0 && !(ks > 0))
    return "linear contact: friction > 0 needs a shear stiffness ks > 0";
  return {};
}

template <bool Viscous, bool Tangential, bool Energy>
inline bool LinearContact::pair(const Vec3& d, double ri, double rj, const Vec3& vi, const Vec3& vj,
                                const Vec3& wi, const Vec3& wj, double meff, double dt, Vec3& shear,
                                ContactForce& out) const {
  return linear_contact<Viscous, Tangential, Energy>(*this, d, ri, rj, vi, vj, wi, wj, meff, dt,
                                                     shear, out);
}

template <bool Viscous, bool Tangential>
inline void LinearContact::batch(double dt, int m, ContactBatch& b) const {
  linear_contact_batch<Viscous, Tangential>(*this, dt, m, b);
}

// The wall pass's order of operations, kept so that walled results stay bitwise those before
// the contact-law slot: the spin term is r_b (n x w_b), the Coulomb test on |F_t|.
inline WallContactForce LinearContact::wall_contact(double delta, const Vec3& n, double rb, double,
                                                    const Vec3& vr, const Vec3& wb, double dt,
                                                    Vec3& shear) const {
  const double fn = kn * delta;
  WallContactForce out;
  out.f = fn * n;
  if (tangential()) {
    const Vec3 vt = vr - dot(vr, n) * n + rb * cross(n, wb);
    shear += dt * vt;
    shear -= dot(shear, n) * n;
    Vec3 ft = -ks * shear;
    const double lim = friction * fn, mag = norm(ft);
    if (mag > lim) {
      shear = (lim / mag) * shear;
      ft = (lim / mag) * ft;
    }
    out.f += ft;
    out.ft = ft;
  }
  return out;
}

} // namespace clastic::dem
