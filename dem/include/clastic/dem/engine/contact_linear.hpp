// The PFC linear contact model as a stateless kernel (style guide point 2): a normal spring with
// optional viscous dashpot, and an incremental tangential spring with optional dashpot and a
// Coulomb limit. The same law as LAMMPS pair gran/hooke/history (Brilliantov et al. 1996 form
// with the Cundall & Strack 1979 tangential spring), which the granular20k benchmark uses.
//
// With n the unit vector from j to i, overlap delta = r_i + r_j - |d|, relative velocity at the
// contact point v = (v_i - v_j) + n x (r_i w_i + r_j w_j) (rigid-body kinematics):
//   F_n  = (kn delta - m_eff gamma_n (v . n)) n         (no clamp: may pull while separating)
//   u_s += v_t dt, then u_s -= (u_s . n) n              (rotated into the contact plane)
//   F_t  = -kt u_s - m_eff gamma_t v_t,  |F_t| <= mu |F_n|; on slip the spring is rescaled so
//          that F_t sits on the limit (u_s = s (u_s + m_eff gamma_t v_t / kt) - m_eff gamma_t
//          v_t / kt, s = mu |F_n| / |F_t|).
// Force on i is F_n + F_t, on j its opposite; torques -r_i n x F_t on i, -r_j n x F_t on j.
// The kernel is symmetric in the pair: swapping i and j flips d, n, v and F (tested).
#pragma once

#include "clastic/dem/engine/vec3.hpp"

#include <cmath>

namespace clastic::dem {

struct LinearContact {
  double kn = 0;      ///< normal stiffness [N/m]
  double kt = 0;      ///< tangential stiffness [N/m]
  double gamma_n = 0; ///< normal viscous damping rate [1/s], force m_eff gamma_n v_n
  double gamma_t = 0; ///< tangential viscous damping rate [1/s]
  double mu = 0;      ///< Coulomb friction coefficient [-]
};

/// What one contact evaluation returns besides the updated shear history.
struct ContactForce {
  Vec3 f;       ///< force on i [N]
  Vec3 nxft;    ///< n x F_t (torque on i is -r_i nxft, on j -r_j nxft) [N]
  double fn = 0;       ///< signed normal force, positive in compression [N]
  double slip_work = 0;  ///< energy dissipated by sliding this step [J] (Energy only)
  double visc_work = 0;  ///< energy dissipated by the dashpots this step [J] (Energy only)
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
    const Vec3 vt = vr - vn * n + cross(n, ri * wi + rj * wj);
    [[maybe_unused]] const double e_before = Energy ? 0.5 * law.kt * dot(shear, shear) : 0.0;
    shear += dt * vt;
    shear -= dot(shear, n) * n;
    Vec3 ft = -law.kt * shear;
    if constexpr (Viscous) ft -= (meff * law.gamma_t) * vt;
    const double ft2 = dot(ft, ft);
    const double fmax = law.mu * std::abs(fn);
    if (ft2 > fmax * fmax) {
      const double s = fmax / std::sqrt(ft2);
      if constexpr (Viscous) {
        const Vec3 c = (meff * law.gamma_t / law.kt) * vt;
        shear = s * (shear + c) - c;
      } else {
        shear = s * shear;
      }
      ft = s * ft;
      // While sliding, the work of the tangential force on the contact, less what the spring
      // stores, is dissipated by friction (the dashpot's share is not separable then).
      if constexpr (Energy)
        out.slip_work = -dot(ft, vt) * dt - (0.5 * law.kt * dot(shear, shear) - e_before);
    } else if constexpr (Energy && Viscous) {
      out.visc_work += meff * law.gamma_t * dot(vt, vt) * dt;
    }
    out.f += ft;
    out.nxft = cross(n, ft);
  }
  return true;
}

} // namespace clastic::dem
