// Bond strengths of a grain: constant, the seed paper's flaw scheme, or a user distribution.
//
// PFC contact bonds of the paper's era take strengths as forces [N]: a bond breaks in tension
// when its tensile normal force exceeds the normal strength, in shear when its shear force
// exceeds the shear strength (seed paper section 2; docs/grains.md). Every scheme gives each
// bond a factor X >= 0 and sets  normal = X * normal_strength,  shear = X * shear_strength  (one
// factor for both by default: a flaw weakens the bond in both modes).
//
// Flaw scheme (seed paper, section 2, Fig. 2): per grain, the probability that a bond is
// unflawed is drawn once, p ~ U(a, b); each bond is then unflawed with probability p
// independently (X = 1), else flawed (X = f). Defaults a = 0.4, b = 1.0, f = 0.05 give on
// average 1 - (a + b) / 2 = 30 % flawed bonds.
//
// Draws (random.hpp, stream GrainStream::Strength of the grain's seed), in this order:
//   flaws:    p = a + (b - a) u0; then for each bond in bond order, flawed if u >= p
//   weibull:  for each bond X = (-ln u)^(1/m)   (scale 1: normal_strength is the scale)
//   normal:   for each bond X = 1 + cv z, z standard normal, redrawn until X > 0
//   list:     for each bond X = factors[k], k uniform over the list
// with independent_shear a second factor is drawn for shear right after each normal factor.
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/core/params.hpp"

#include <cstdint>
#include <vector>

namespace clastic::dem {

enum class StrengthScheme { Constant, Flaws, Weibull, Normal, List };

struct BondStrengthSpec {
  StrengthScheme scheme = StrengthScheme::Flaws;
  double normal_strength = 0.5;   ///< tensile strength of an unflawed bond [N]
  double shear_strength = 0.5;    ///< shear strength of an unflawed bond [N]
  double unflawed_min = 0.4;      ///< a: lower end of U(a, b) [-]
  double unflawed_max = 1.0;      ///< b: upper end of U(a, b) [-]
  double flaw_factor = 0.05;      ///< f: flawed strength / unflawed strength [-]
  double weibull_modulus = 3.0;   ///< weibull: modulus of the bond factor [-]
  double cv = 0.2;                ///< normal: coefficient of variation before truncation [-]
  std::vector<double> factors;    ///< list: factors to draw from, each with equal probability
  bool independent_shear = false; ///< weibull/normal/list: separate factor for shear
};

struct BondStrengths {
  std::vector<double> normal_strength; ///< [N] per bond
  std::vector<double> shear_strength;  ///< [N] per bond
  std::vector<std::uint8_t> flawed;    ///< flaws: 1 where flawed; other schemes: all 0
  double unflawed_probability = 1.0;   ///< flaws: this grain's p; other schemes: 1
};

/// Strengths of the `n_bonds` bonds of the grain with seed `seed`.
[[nodiscard]] BondStrengths draw_bond_strengths(const BondStrengthSpec& spec, std::size_t n_bonds,
                                                std::uint64_t seed);

/// The `bond_strength` section; `factors` (a list) is read beside the declared scalars.
const ParamTable& bond_strength_param_table();
[[nodiscard]] BondStrengthSpec bond_strength_spec_from(const Section& sec);

} // namespace clastic::dem
