// Crushable grains: agglomerates of equal balls on a crystal lattice, cut by a sphere around a
// central ball and held together by bonds between touching balls (seed paper section 2;
// Robertson 2000; docs/grains.md).
//
// A grain is built in its lattice frame (x along the close-packed row a1, z along the c axis for
// HCP, along the cube axes for SC and FCC), then optionally loses some balls at random, is
// centred on the centroid of its balls and is rotated. The output is a plain struct that the DEM
// engine consumes: ball centres relative to the grain centre, one radius, bonds as index pairs.
//
// Counts (docs/grains.md, derived by counting lattice sites; tested):
//   HCP, cutoff 2d:        57 balls, 228 bonds, mean coordination 8.0, D = 5d
//   SC,  cutoff sqrt(5)d:  57 balls, 108 bonds, D = 2 sqrt(5) d + d
#pragma once

#include "clastic/core/params.hpp"
#include "clastic/dem/engine/contact_law.hpp"
#include "clastic/dem/engine/vec3.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace clastic::dem {

enum class Lattice {
  Hcp,         ///< hexagonal close packed, ideal c/a = sqrt(8/3), ABAB stacking
  SimpleCubic, ///< simple cubic, lattice constant d
  Fcc,         ///< face-centred cubic (cubic close packed), ABC stacking
};

enum class Orientation {
  Random, ///< uniform over all rotations (Haar measure)
  Axial,  ///< uniform rotation about the z axis only (the platen axis)
  Fixed,  ///< lattice frame = grain frame
};

/// What the grain's balls and bonds are made of (seed paper: kn = ks = 4e6 N/m, friction 0.5;
/// density and bond stiffness not given, docs/grains.md).
struct GrainMaterial {
  double density = 2650; ///< ball density [kg/m^3] (quartz)
  /// The contact law between balls, of one grain and of two (grain.law; linear by default,
  /// kn = ks = 4e6 N/m and friction 0.5 as the seed paper's).
  ContactLaw contact = LinearContact{4e6, 4e6, 0.0, 0.0, 0.5};
  double bond_kn = 4e6; ///< contact bond normal stiffness [N/m]
  double bond_ks = 4e6; ///< contact bond shear stiffness [N/m]
};

struct GrainSpec {
  Lattice lattice = Lattice::Hcp;
  double ball_diameter = 1e-4; ///< d [m]
  double cutoff_ratio = 2.0;   ///< radius of the cutting sphere / d [-]
  double omit_fraction = 0.0;  ///< share of the lattice sphere's balls removed at random [-]
  Orientation orientation = Orientation::Random;
  GrainMaterial material;
};

using Bond = std::array<std::int32_t, 2>; ///< ball indices, first < second

struct Grain {
  std::vector<Vec3> centres;    ///< ball centres relative to the grain centre [m]
  double radius = 0;            ///< ball radius d / 2 [m]
  std::vector<Bond> bonds;      ///< touching pairs, sorted, first < second
  double bounding_diameter = 0; ///< D = 2 (max |centre| + radius), about the grain centre [m]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity(); ///< lattice frame -> grain frame
  std::vector<std::int32_t> site; ///< each ball's index among the lattice sphere's sites
  std::int32_t n_sites = 0;       ///< balls of the lattice sphere before omission

  [[nodiscard]] std::size_t n_balls() const { return centres.size(); }
  [[nodiscard]] double ball_diameter() const { return 2 * radius; }
};

/// Sites of `lattice` (nearest-neighbour distance d) within cutoff_ratio * d of a central site,
/// in the lattice frame, the central site first, then by distance (ties in a fixed index order).
/// A site exactly on the cutoff sphere is inside (relative tolerance 1e-9: 57 needs it).
[[nodiscard]] std::vector<Vec3> lattice_sphere(Lattice lattice, double d, double cutoff_ratio);

/// Pairs (i < j) whose centre distance equals d within a relative 1e-9: touching balls.
[[nodiscard]] std::vector<Bond> touching_pairs(const std::vector<Vec3>& centres, double d);

/// Build one grain. `seed` selects the orientation and the omitted balls through independent
/// sub-streams (random.hpp). Throws NumericalError if no connected grain is found after
/// omission (an omission that splits the grain is redrawn, up to 1000 times).
[[nodiscard]] Grain build_grain(const GrainSpec& spec, std::uint64_t seed);

/// Label each ball with its connected piece through the bonds with alive[b] != 0 (all bonds
/// when `alive` is empty). Pieces are numbered 0, 1, ... in order of their smallest ball index.
[[nodiscard]] std::vector<std::int32_t> connected_pieces(std::size_t n_balls,
                                                         const std::vector<Bond>& bonds,
                                                         const std::vector<std::uint8_t>& alive);

/// The `grain` section (docs/parameters.md) and its reading; relations checked with file:line.
const ParamTable& grain_param_table();
[[nodiscard]] GrainSpec grain_spec_from(const ParamValues& v);

[[nodiscard]] const char* lattice_name(Lattice l);

} // namespace clastic::dem
