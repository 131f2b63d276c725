// A bonded scene: a simple cubic lattice of crushable grains (grain.hpp: 57-ball HCP grains
// of cutoff 2d by default) in a fully periodic box, each grain held together by PFC contact
// bonds between its touching balls (bonds.hpp) with strengths from a bond-strength scheme
// (grain_strength.hpp: the seed paper's flaw scheme by default). No bond joins two grains.
//
// Geometry: grain g = gx + nx (gy + ny gz) sits at ((gx + 1/2) a, (gy + 1/2) a, (gz + 1/2) a)
// with lattice spacing a = spacing_ratio * D, D the grain's bounding diameter (5d for HCP-57),
// in the box [0, nx a] x [0, ny a] x [0, nz a]. Every ball lies inside its grain's bounding
// sphere, so spacing_ratio >= 1 guarantees that balls of different grains do not overlap (they
// may touch where two bounding spheres meet). Each grain is built with its own seed,
// population_seed(seed, g) (crush.hpp), so grain g is the same grain whatever the lattice size.
//
// Physics (seed paper sections 2 and 4): ball contacts kn = ks = 4e6 N/m with Coulomb
// friction 0.5 between grains; bonds with the same stiffness; local damping 0.7 (PFC's
// default; the paper gives none).
// Ball ids are the ball indices (grain by grain); grain ids are g.
#pragma once

#include "clastic/dem/engine/system.hpp"
#include "clastic/dem/grains/grain.hpp"
#include "clastic/dem/grains/grain_strength.hpp"

#include <array>
#include <cstdint>

namespace clastic::dem {

struct BondedLatticeSpec {
  GrainSpec grain;                      ///< default: HCP, cutoff 2d, d = 0.1 mm, random
  BondStrengthSpec strength;            ///< default: flaw scheme, 5 N unflawed, 5 % flawed
  std::array<int, 3> n_grains{2, 2, 2}; ///< grains along x, y, z
  double spacing_ratio = 1.0;           ///< lattice spacing / grain bounding diameter, >= 1
  double density = 2650.0;              ///< ball density [kg/m^3] (quartz)
  double kn = 4.0e6;                    ///< contact normal stiffness [N/m]
  double ks = 4.0e6;                    ///< contact shear stiffness [N/m]
  double friction = 0.5;                ///< contact friction coefficient [-]
  double bond_kn = 4.0e6;               ///< bond normal stiffness [N/m]
  double bond_ks = 4.0e6;               ///< bond shear stiffness [N/m]
  double local_damping = 0.7;           ///< PFC local damping alpha [-] (0: off)
  double dt_safety = 0.8;               ///< time step / critical estimate (below) [-]
  double skin_ratio = 0.2;              ///< Verlet skin / ball diameter [-]
  std::uint64_t seed = 1;               ///< base seed of the grains' orientation and strengths
};

/// What build_bonded_lattice made.
struct BondedLattice {
  std::size_t n_grains = 0, n_balls = 0, n_bonds = 0;
  std::size_t n_flawed = 0;  ///< bonds with the flaw factor (flaw scheme only)
  double grain_diameter = 0; ///< bounding diameter D of one grain [m]
  double spacing = 0;        ///< lattice spacing a [m]
  double dt = 0;             ///< time step set on the System [s]
};

/// Critical time step estimate for equal balls of mass m and radius r under the stiffness
/// `k_max` (the largest of the contact and bond stiffnesses), at most 12 neighbours each (the
/// kissing number of equal spheres). PFC's translational estimate sqrt(m / K) with K = 12 k_max
/// (a factor 2 inside the central-difference limit 2 sqrt(m / K)), and the rotational one
/// sqrt(I / (K r^2)) = sqrt(0.4 m / K) with I = 2/5 m r^2, which is the smaller:
///   dt_crit = sqrt(0.4 m / (12 k_max)).
[[nodiscard]] double bonded_lattice_critical_dt(double mass, double k_max);

/// Fill `s` (balls, box, bonds, contact law, damping, dt, skin) with the scene; the caller then
/// sets a box velocity if it wants one and calls s.init(). Replaces whatever `s` held.
/// Throws NumericalError on a spec that cannot be built (non-positive sizes, spacing < 1).
BondedLattice build_bonded_lattice(const BondedLatticeSpec& spec, System& s);

/// Start the grains of `s` as rigid bodies in a cell deforming at edge velocity
/// `box_velocity` (and set it on `s`). The engine remaps positions affinely every step and
/// integrates the velocity relative to that field (system.hpp, step 5), so balls at rest would
/// be squeezed with the cell: a sudden strain rate e = L'/L compresses every bond by e d dt a
/// step until the grain has pushed its balls up to speed, an impulse that breaks weak bonds
/// before any grain touches another. Giving ball b of grain g the velocity
///   u_b,k = -(L'_k / L_k) (x_b,k - X_g,k),   X_g the centroid of grain g,
/// cancels the affine field inside each grain: grains start rigid and are loaded only through
/// their contacts. Each ball is also moved back by dt u_b: the engine evaluates forces after
/// the drift and before the step's remap, which would otherwise stretch every bond by
/// |L'/L| dt d (0.047 N at the benchmark's rate); so the force pass sees each grain at its
/// built shape. Call after build_bonded_lattice (it uses s.dt()) and before s.init().
void start_rigid_grains(System& s, Vec3 box_velocity);

/// Near-cubic grain counts (nx <= ny <= nz, nz / nx <= 1.25 where possible) whose product
/// is closest to target_balls / balls_per_grain (ties: the smaller product), at least 1 each.
[[nodiscard]] std::array<int, 3> lattice_for_balls(double target_balls,
                                                   std::size_t balls_per_grain);

} // namespace clastic::dem
