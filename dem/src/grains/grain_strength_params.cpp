// The declared `bond_strength` section (docs/parameters.md, docs/grains.md).
#include "clastic/dem/grains/grain_strength.hpp"

#include <fmt/format.h>

#include <cmath>

namespace clastic::dem {

const ParamTable& bond_strength_param_table() {
  static const ParamTable t(
      "bond_strength",
      "Strengths of a grain's contact bonds, as forces (PFC contact bonds). Each bond gets a "
      "factor X: normal = X normal_strength, shear = X shear_strength. A list `factors: [...]` "
      "is read for scheme: list.",
      {
          choice("scheme", {"constant", "flaws", "weibull", "normal", "list"}, "flaws",
                 "X = 1; the seed paper's flaws; Weibull(m, 1); normal(1, cv) truncated at 0; "
                 "drawn from `factors`"),
          positive("normal_strength", "N", 0.5,
                   "tensile strength of an unflawed bond (the paper gives none: docs/grains.md)"),
          positive("shear_strength", "N", 0.5, "shear strength of an unflawed bond"),
          real("unflawed_min", "-", 0.4, 0.0, 1.0,
               "flaws: a, lower end of the per-grain unflawed probability U(a, b)"),
          real("unflawed_max", "-", 1.0, 0.0, 1.0,
               "flaws: b, upper end of the per-grain unflawed probability U(a, b)"),
          real("flaw_factor", "-", 0.05, 0.0, 1.0, "flaws: f, flawed / unflawed strength"),
          real("weibull_modulus", "-", 3.0, 0.1, 100.0, "weibull: modulus m of the bond factor"),
          real("cv", "-", 0.2, 0.0, 0.5,
               "normal: coefficient of variation of the bond factor before truncation at 0", true,
               false),
          boolean("independent_shear", false,
                  "weibull, normal, list: draw the shear factor separately from the normal one"),
      });
  return t;
}

BondStrengthSpec bond_strength_spec_from(const Section& sec) {
  const auto v = sec.read(bond_strength_param_table(), {"factors"});
  BondStrengthSpec s;
  const auto& name = v.text("scheme");
  s.scheme = name == "constant"  ? StrengthScheme::Constant
             : name == "flaws"   ? StrengthScheme::Flaws
             : name == "weibull" ? StrengthScheme::Weibull
             : name == "normal"  ? StrengthScheme::Normal
                                 : StrengthScheme::List;
  s.normal_strength = v.real("normal_strength");
  s.shear_strength = v.real("shear_strength");
  s.unflawed_min = v.real("unflawed_min");
  s.unflawed_max = v.real("unflawed_max");
  s.flaw_factor = v.real("flaw_factor");
  s.weibull_modulus = v.real("weibull_modulus");
  s.cv = v.real("cv");
  s.independent_shear = v.boolean("independent_shear");

  // A parameter the scheme does not use is an error, never silently ignored.
  const auto only_for = [&](const char* key, std::initializer_list<StrengthScheme> schemes,
                            const char* which) {
    bool used = false;
    for (auto x : schemes)
      used = used || x == s.scheme;
    v.require(!v.given(key) || used, key, "not used by scheme: " + name,
              std::string("remove it, or set scheme: ") + which);
  };
  using S = StrengthScheme;
  only_for("unflawed_min", {S::Flaws}, "flaws");
  only_for("unflawed_max", {S::Flaws}, "flaws");
  only_for("flaw_factor", {S::Flaws}, "flaws");
  only_for("weibull_modulus", {S::Weibull}, "weibull");
  only_for("cv", {S::Normal}, "normal");
  only_for("independent_shear", {S::Weibull, S::Normal, S::List}, "weibull, normal or list");
  v.require(s.unflawed_min <= s.unflawed_max, "unflawed_min", "exceeds unflawed_max",
            fmt::format("unflawed_min <= unflawed_max (= {})", s.unflawed_max));

  if (s.scheme == StrengthScheme::List) {
    if (!sec.has("factors"))
      throw InputError(sec.where(), sec.key_path("factors"), "",
                       "scheme: list needs a list of factors", "factors: [x1, x2, ...], x > 0");
    s.factors = sec.reals("factors");
    const auto items = sec.child("factors").items();
    if (s.factors.empty())
      throw InputError(sec.where(), sec.key_path("factors"), "[]", "empty list",
                       "at least one factor > 0");
    for (std::size_t k = 0; k < s.factors.size(); ++k)
      if (!(s.factors[k] > 0.0) || !std::isfinite(s.factors[k]))
        throw InputError(items[k].where(), items[k].path(), items[k].scalar(),
                         "factor out of range", "(0, inf)");
  } else if (sec.has("factors")) {
    const auto fs = sec.child("factors");
    throw InputError(fs.where(), fs.path(), "<list>", "not used by scheme: " + name,
                     "remove it, or set scheme: list");
  }
  return s;
}

} // namespace clastic::dem
