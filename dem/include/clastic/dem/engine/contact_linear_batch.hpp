// The linear contact law of contact_linear.hpp over a batch of contacts at once, one SIMD lane
// per contact (System's force pass without energy terms). Kept apart from the scalar kernel
// so that the bulk of the engine does not depend on it.
#pragma once

#include "clastic/dem/engine/contact_linear.hpp"

#include <cmath>

namespace clastic::dem {

/// A batch of touching contacts in structure-of-arrays form, for linear_contact_batch(): the
/// force pass gathers up to kSize contacts into it, runs the law over all of them at once (one
/// SIMD lane per contact) and scatters the results.
struct ContactBatch {
  static constexpr int kSize = 128;
  // Inputs: separation d = x_i - x_j (image included), r_i + r_j, v_i - v_j, r_i w_i + r_j w_j,
  // effective mass; shear history u_s (updated in place).
  alignas(64) double dx[kSize], dy[kSize], dz[kSize], rs[kSize];
  alignas(64) double vx[kSize], vy[kSize], vz[kSize];
  alignas(64) double wx[kSize], wy[kSize], wz[kSize];
  alignas(64) double meff[kSize];
  alignas(64) double ux[kSize], uy[kSize], uz[kSize];
  // Outputs: force on i and n x F_t.
  alignas(64) double fx[kSize], fy[kSize], fz[kSize];
  alignas(64) double tx[kSize], ty[kSize], tz[kSize];
};

/// linear_contact() over the first m contacts of a batch, every one of them touching
/// (|d| < r_i + r_j), without energy terms. Branch-free: the Coulomb test selects per lane, so
/// the loop runs in SIMD lanes. Every lane performs the same IEEE operations in the same order
/// as linear_contact(), so the results are bitwise those of the scalar kernel (the library is
/// built with -ffp-contract=off; test EngineContactBatch.*).
template <bool Viscous, bool Tangential>
inline void linear_contact_batch(const LinearContact& law, double dt, int m, ContactBatch& b) {
  const double kn = law.kn, mkt = -law.kt, gn = law.gamma_n, gt = law.gamma_t, kt = law.kt;
  const double mu = law.mu;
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
      double ftx = mkt * ux, fty = mkt * uy, ftz = mkt * uz;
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
        const double c = b.meff[k] * gt / kt;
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

} // namespace clastic::dem
