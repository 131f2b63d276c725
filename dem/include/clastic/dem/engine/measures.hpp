// Measures of the state of a System, taken every N steps (they read the pair slots of the last
// force pass, so call them between steps).
//
// Love-Weber stress (Love 1927; Weber 1966; Christoffersen et al. 1981), compression positive:
//   sigma_ab = (1/V) [ sum_contacts d_a F_b + sum_balls m v_a v_b ],
// d = x_i - x_j (image included) and F the force on i; the sum runs over touching pairs and
// intact bonds. The kinetic part is reported apart.
#pragma once

#include "clastic/dem/engine/system.hpp"

#include <array>

namespace clastic::dem {

struct Measures {
  std::array<double, 6> stress{}; ///< Love-Weber, contacts and bonds, Voigt xx yy zz yz xz xy [Pa]
  std::array<double, 6> stress_kinetic{}; ///< sum m v v / V [Pa]
  /// Love-Weber share of the wall contacts (System::wall_virial() / V) [Pa]: stress +
  /// stress_walls is the average over every contact of a walled sample.
  std::array<double, 6> stress_walls{};
  double pressure = 0;       ///< trace(stress)/3 (contacts and bonds) [Pa]
  long n_contacts = 0;       ///< touching pairs
  double coordination = 0;   ///< 2 n_contacts / n_balls
  double kinetic_energy = 0; ///< translational + rotational [J]
  double strain_energy =
      0;                  ///< in contact springs: kn delta^2 / 2 + ks |u_s|^2 / 2 (linear law) [J]
  double bond_energy = 0; ///< in intact bonds: kn (d0 - |d|)^2 / 2 + ks |u_s|^2 / 2 [J]
  double porosity = 0;    ///< 1 - solid volume / box volume (periodic box)
  double unbalanced = 0;  ///< mean |F_ball| / mean |F_contact|
  double volume = 0;      ///< volume the stress refers to [m^3]
};

/// `volume`: the reference volume (0: the periodic box's).
[[nodiscard]] Measures measure(const System& s, double volume = 0);

/// Extent of a walled sample: per axis the gap between the innermost two opposite walls
/// normal to it, else the box edge; walled_volume() is their product (the box volume when
/// there are no walls).
[[nodiscard]] Vec3 walled_extent(const System& s);
[[nodiscard]] double walled_volume(const System& s);
/// Area of the sample's face under wall w: walled_volume / extent along its normal for an
/// axis-aligned wall, else the wall's own `area`.
[[nodiscard]] double wall_face_area(const System& s, std::size_t w);

/// Normal stress n . sigma . n of a Voigt stress (xx yy zz yz xz xy) along unit normal n.
[[nodiscard]] double normal_stress(const std::array<double, 6>& sigma, const Vec3& n);

} // namespace clastic::dem
