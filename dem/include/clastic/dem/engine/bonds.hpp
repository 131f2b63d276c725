// PFC contact bonds (Itasca PFC3D 2.0-4.0 manuals, "contact-bond model"; Potyondy & Cundall 2004
// sec. 2.2): a bond at the contact point of two balls with normal and shear stiffness and
// tensile and shear strengths [N]. While intact it carries tension and never slips; it carries
// no moment. It breaks
//   - in tension when the tensile normal force reaches the tensile strength: both forces drop
//     to zero;
//   - in shear when |F_s| reaches the shear strength: the pair goes on as an ordinary
//     frictional contact if it is in compression (its shear history is kept, so the Coulomb
//     limit applies from the next step), else the forces drop to zero.
// A bonded pair gets the bond law and no contact force (the neighbour list excludes it).
//
// Bonds are a persistent flat array (a bond lives until it breaks, unlike a contact; see
// docs/architecture.md, "Bonds are not contacts"): ball indices, reference distance, stiffness,
// strengths, shear history, alive flag. Forces are computed per bond into a slot and each ball
// sums its own bonds in bond order (race-free, thread-count independent).
#pragma once

#include "clastic/dem/engine/vec3.hpp"

#include <cstdint>
#include <vector>

namespace clastic::dem {

enum class BreakMode : std::int8_t { Tensile = 0, Shear = 1 };

/// One break, kept for the record (glossary: step, time, ball_id, grain_id, mode, position,
/// force).
struct BreakEvent {
  long step = 0;
  double time = 0;
  std::int64_t ball_i = 0, ball_j = 0; ///< user ids
  std::int32_t grain = -1;
  BreakMode mode = BreakMode::Tensile;
  Vec3 position; ///< contact point [m]
  double fn = 0; ///< normal force at break, positive in compression [N]
  double fs = 0; ///< shear force magnitude at break [N]
};

struct BondList {
  std::vector<std::uint32_t> i, j;     ///< ball indices, i < j
  std::vector<double> d0;              ///< reference centre distance (zero force) [m]
  std::vector<double> kn, ks;          ///< stiffness [N/m]
  std::vector<double> normal_strength; ///< normal (tensile) strength [N]
  std::vector<double> shear_strength;  ///< shear strength [N]
  std::vector<Vec3> us;                ///< shear displacement history [m]
  std::vector<std::uint8_t> alive;
  std::vector<std::int32_t> grain; ///< grain the bond belongs to (-1 none)

  [[nodiscard]] std::size_t size() const { return i.size(); }
  void add(std::uint32_t a, std::uint32_t b, double ref_distance, double k_n, double k_s,
           double normal, double shear, std::int32_t grain_id = -1);
  [[nodiscard]] std::size_t n_intact() const;
};

/// Result of one bond evaluation.
struct BondForce {
  Vec3 f;          ///< force on i [N]
  Vec3 nxft;       ///< n x F_s (torque on i is -r_i nxft, on j -r_j nxft)
  double fn = 0;   ///< normal force, positive in compression [N]
  double fs = 0;   ///< |F_s| [N]
  int broken = -1; ///< -1 intact, else BreakMode
};

/// The contact-bond law for separation d = x_i - x_j. Shear is incremental as in the linear
/// contact (rotated into the contact plane), never limited by friction while intact.
inline BondForce contact_bond(double kn, double ks, double d0, double normal_strength,
                              double shear_strength, const Vec3& d, double ri, double rj,
                              const Vec3& vi, const Vec3& vj, const Vec3& wi, const Vec3& wj,
                              double dt, Vec3& us) {
  BondForce out;
  const double r = norm(d);
  const Vec3 n = d * (1.0 / r);
  const Vec3 vr = vi - vj;
  const double vn = dot(vr, n);
  const Vec3 vt = vr - vn * n + cross(n, ri * wi + rj * wj);
  us += dt * vt;
  us -= dot(us, n) * n;
  out.fn = kn * (d0 - r);
  const Vec3 ft = -ks * us;
  out.fs = norm(ft);
  if (-out.fn >= normal_strength) {
    out.broken = int(BreakMode::Tensile);
  } else if (out.fs >= shear_strength) {
    out.broken = int(BreakMode::Shear);
  }
  out.f = out.fn * n + ft;
  out.nxft = cross(n, ft);
  return out;
}

} // namespace clastic::dem
