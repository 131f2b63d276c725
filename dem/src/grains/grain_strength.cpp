// Drawing bond strengths (grain_strength.hpp gives the schemes and the order of the draws).
#include "clastic/dem/grains/grain_strength.hpp"

#include "clastic/dem/engine/random.hpp"

namespace clastic::dem {

BondStrengths draw_bond_strengths(const BondStrengthSpec& spec, std::size_t n_bonds,
                                  std::uint64_t seed) {
  BondStrengths s;
  s.normal_strength.resize(n_bonds);
  s.shear_strength.resize(n_bonds);
  s.flawed.assign(n_bonds, 0);
  Rng rng(seed, GrainStream::Strength);

  if (spec.scheme == StrengthScheme::Flaws) {
    s.unflawed_probability = rng.uniform(spec.unflawed_min, spec.unflawed_max);
    for (std::size_t b = 0; b < n_bonds; ++b) {
      const bool flawed = !rng.bernoulli(s.unflawed_probability);
      const double x = flawed ? spec.flaw_factor : 1.0;
      s.flawed[b] = flawed ? 1 : 0;
      s.normal_strength[b] = x * spec.normal_strength;
      s.shear_strength[b] = x * spec.shear_strength;
    }
    return s;
  }

  const auto factor = [&]() -> double {
    switch (spec.scheme) {
    case StrengthScheme::Weibull:
      return rng.weibull(spec.weibull_modulus);
    case StrengthScheme::Normal: {
      // Truncated below at 0 by rejection: a bond has no negative strength. For cv <= 0.5 the
      // truncation removes under 2.3 % of the mass.
      double x = 0;
      do
        x = 1.0 + spec.cv * rng.normal();
      while (x <= 0.0);
      return x;
    }
    case StrengthScheme::List:
      return spec.factors[rng.index(spec.factors.size())];
    case StrengthScheme::Constant:
    case StrengthScheme::Flaws:
      break;
    }
    return 1.0;
  };
  for (std::size_t b = 0; b < n_bonds; ++b) {
    const double xn = factor();
    const double xs = spec.independent_shear ? factor() : xn;
    s.normal_strength[b] = xn * spec.normal_strength;
    s.shear_strength[b] = xs * spec.shear_strength;
  }
  return s;
}

} // namespace clastic::dem
