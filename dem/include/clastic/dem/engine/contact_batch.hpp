// What every contact law of the slot (contact_law.hpp) shares: the result of one contact
// evaluation, the structure-of-arrays batch the SIMD pass fills, the result of a (wall, ball)
// contact, and the relative tangential velocity at the contact point.
#pragma once

#include "clastic/dem/engine/vec3.hpp"

namespace clastic::dem {

/// What one contact evaluation returns besides the updated shear history.
struct ContactForce {
  Vec3 f;               ///< force on i [N]
  Vec3 nxft;            ///< n x F_t (torque on i is -r_i nxft, on j -r_j nxft) [N]
  double fn = 0;        ///< signed normal force, positive in compression [N]
  double slip_work = 0; ///< energy dissipated by sliding this step [J] (Energy only)
  double visc_work = 0; ///< energy dissipated by the dashpots this step [J] (Energy only)
};

/// The force of a wall on a ball and its tangential part (torque on the ball -r_b n x F_t).
struct WallContactForce {
  Vec3 f, ft;
};

/// Relative tangential velocity at the contact point of a pair (rigid-body kinematics), with n
/// the unit normal from j to i, vr = v_i - v_j, vn = vr . n and ws = r_i w_i + r_j w_j:
///   v_t = (vr - vn n) + n x ws.
/// Written once for the scalar kernels, the bond pass and the bond-to-contact hand-over; the
/// SIMD batch kernels spell out the same operations per lane, in the same order.
inline Vec3 tangential_velocity(const Vec3& vr, double vn, const Vec3& n, const Vec3& ws) {
  return vr - vn * n + cross(n, ws);
}

/// A batch of touching contacts in structure-of-arrays form, for a law's batch kernel: the
/// force pass gathers up to kSize contacts into it, runs the law over all of them at once (one
/// SIMD lane per contact) and scatters the results.
struct ContactBatch {
  static constexpr int kSize = 128;
  // Inputs: separation d = x_i - x_j (image included), r_i + r_j, v_i - v_j, r_i w_i + r_j w_j,
  // effective mass; shear history u_s (updated in place); the reduced radius
  // r_i r_j / (r_i + r_j), gathered only for a law whose kReducedRadius is true.
  alignas(64) double dx[kSize], dy[kSize], dz[kSize], rs[kSize];
  alignas(64) double vx[kSize], vy[kSize], vz[kSize];
  alignas(64) double wx[kSize], wy[kSize], wz[kSize];
  alignas(64) double meff[kSize];
  alignas(64) double ux[kSize], uy[kSize], uz[kSize];
  alignas(64) double rr[kSize];
  // Outputs: force on i and n x F_t.
  alignas(64) double fx[kSize], fy[kSize], fz[kSize];
  alignas(64) double tx[kSize], ty[kSize], tz[kSize];
};

} // namespace clastic::dem
