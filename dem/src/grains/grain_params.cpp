// The declared `grain` section (docs/parameters.md, docs/grains.md).
#include "clastic/dem/grains/grain.hpp"

#include <fmt/format.h>

#include <cmath>

namespace clastic::dem {

namespace {
/// `out` and the ball contact law, declared as a scene's `contact` table (contact_law_specs), with
/// the seed paper's linear law as the default: kn = ks = 4e6 N/m, friction 0.5.
std::vector<ParamSpec> with_contact_specs(std::vector<ParamSpec> out) {
  const std::size_t first = out.size();
  const auto law = contact_law_specs();
  out.insert(out.end(), law.begin(), law.end());
  for (std::size_t k = first; k < out.size(); ++k) {
    ParamSpec& s = out[k];
    if (s.name == "kn")
      s.default_value = 4e6, s.doc = "ball contact normal stiffness (law linear; seed paper)";
    if (s.name == "ks")
      s.default_value = 4e6, s.doc = "ball contact shear stiffness (law linear; seed paper)";
    if (s.name == "friction")
      s.default_value = 0.5, s.doc = "ball-ball friction coefficient (seed paper)";
  }
  return out;
}
} // namespace

const ParamTable& grain_param_table() {
  static const ParamTable t(
      "grain",
      "A crushable grain: equal balls on a lattice within a cutting sphere around a central "
      "ball, bonded where they touch (seed paper section 2; default HCP-57: cutoff 2 d gives 57 "
      "balls, 228 bonds, D = 5 d).",
      with_contact_specs({
          choice("lattice", {"hcp", "sc", "fcc"}, "hcp",
                 "hexagonal close packed, simple cubic or face-centred cubic lattice"),
          positive("ball_diameter", "m", 1e-4,
                   "ball diameter d, also the lattice's nearest-neighbour distance"),
          real("cutoff_ratio", "-", 2.0, 1.0, 10.0,
               "radius of the cutting sphere / d; sites on the sphere are inside (57 balls: "
               "hcp 2, sc sqrt(5) = 2.2360679775)"),
          real("omit_fraction", "-", 0.0, 0.0, 0.9,
               "share of the balls removed at random (rounded to a count); a draw that splits "
               "the grain is redrawn"),
          choice("orientation", {"random", "axial", "fixed"}, "random",
                 "uniform random rotation, random rotation about z (the platen axis) only, or "
                 "the lattice frame"),
          positive("density", "kg/m^3", 2650.0, "ball density (quartz; the paper gives none)"),
          positive("bond_kn", "N/m", 4e6,
                   "contact bond normal stiffness (PFC contact bond: the contact's, by default)"),
          positive("bond_ks", "N/m", 4e6, "contact bond shear stiffness"),
          integer("seed", 1, 0, 9007199254740991L,
                  "base seed; grain i of a population uses an independent stream derived from "
                  "(seed, i)"),
      }));
  return t;
}

GrainSpec grain_spec_from(const ParamValues& v) {
  GrainSpec s;
  const auto& l = v.text("lattice");
  s.lattice = l == "hcp" ? Lattice::Hcp : l == "sc" ? Lattice::SimpleCubic : Lattice::Fcc;
  s.ball_diameter = v.real("ball_diameter");
  s.cutoff_ratio = v.real("cutoff_ratio");
  s.omit_fraction = v.real("omit_fraction");
  const auto& o = v.text("orientation");
  s.orientation = o == "random"  ? Orientation::Random
                  : o == "axial" ? Orientation::Axial
                                 : Orientation::Fixed;
  s.material.density = v.real("density");
  s.material.contact = read_contact_law(v);
  s.material.bond_kn = v.real("bond_kn");
  s.material.bond_ks = v.real("bond_ks");
  // At least two balls must remain after omission (connectivity is checked when building).
  const auto n = lattice_sphere(s.lattice, 1.0, s.cutoff_ratio).size();
  const auto n_omit = static_cast<std::size_t>(std::llround(s.omit_fraction * double(n)));
  v.require(n_omit + 2 <= n, "omit_fraction",
            fmt::format("removes {} of the {} balls of this {} grain", n_omit, n, l),
            fmt::format("at most {} balls removed: omit_fraction <= {:.4g}", n - 2,
                        (double(n) - 2.0) / double(n)));
  return s;
}

} // namespace clastic::dem
