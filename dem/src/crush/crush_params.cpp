// The declared `crush` section: platens, loading, failure criterion, population.
#include "clastic/dem/crush/crush.hpp"

namespace clastic::dem {

const ParamTable& crush_param_table() {
  static const ParamTable t(
      "crush",
      "Single-grain platen test (docs/grains.md): the grain between two rigid platens normal to "
      "z, the upper one moving down at constant speed; sigma = F_peak / D^2.",
      {
          positive("platen_speed", "m/s", 0.05,
                   "speed of the upper platen (halving it moves the median grain's peak force "
                   "by < 0.3 %; single brittle grains jump by more at any speed: docs/grains.md)"),
          positive("platen_kn", "N/m", 4e6, "platen normal stiffness"),
          positive("platen_ks", "N/m", 4e6, "platen shear stiffness"),
          real("platen_friction", "-", 0.5, 0.0, 10.0, "platen-ball friction coefficient"),
          real("damping", "-", 0.7, 0.0, 1.0, "local damping alpha (PFC): F (1 - alpha sgn(F v))",
               false, true),
          real("dt_safety", "-", 0.8, 0.0, 1.0, "time step / critical time step", true, false),
          real("max_strain", "-", 0.2, 0.0, 0.9, "end of the test: platen travel / D", true),
          real("post_failure_strain", "-", 0.02, 0.0, 0.5,
               "further platen travel / D after failure before the fragments are counted"),
          real("drop_fraction", "-", 0.5, 0.0, 1.0,
               "failure: the platen force falls below (1 - drop_fraction) x its peak so far", true,
               true),
          real("min_peak_ratio", "-", 0.1, 0.0, 100.0,
               "failure counts only once the peak force exceeds this x "
               "bond_strength.normal_strength"),
          integer("sample_every", 50, 1, 100000000, "time steps between samples of the curve"),
          integer("n_grains", 100, 1, 1000000, "grains in the population, each its own seed"),
          integer("threads", 0, 0, 4096, "OpenMP threads over grains (0: the default)"),
          integer("curves", 10, 0, 1000000,
                  "force-displacement curves kept in the record (the first grains)"),
          real("confidence", "-", 0.95, 0.0, 1.0, "of the Weibull maximum-likelihood intervals",
               true, true),
      });
  return t;
}

PlatenSpec platen_spec_from(const ParamValues& v) {
  PlatenSpec p;
  p.speed = v.real("platen_speed");
  p.kn = v.real("platen_kn");
  p.ks = v.real("platen_ks");
  p.friction = v.real("platen_friction");
  p.damping = v.real("damping");
  p.dt_safety = v.real("dt_safety");
  p.max_strain = v.real("max_strain");
  p.post_failure_strain = v.real("post_failure_strain");
  p.drop_fraction = v.real("drop_fraction");
  p.min_peak_ratio = v.real("min_peak_ratio");
  p.sample_every = v.integer("sample_every");
  return p;
}

CrushSetup read_crush_setup(const InputFile& input) {
  const Section root = input.root();
  root.only_keys({"grain", "bond_strength", "crush"});
  CrushSetup c;
  const auto gv = root.child("grain").read(grain_param_table());
  c.grain = grain_spec_from(gv);
  c.seed = static_cast<std::uint64_t>(gv.integer("seed"));
  c.bonds = bond_strength_spec_from(root.child("bond_strength"));
  const auto bv = root.child("bond_strength").read(bond_strength_param_table(), {"factors"});
  const auto cv = root.child("crush").read(crush_param_table());
  c.platen = platen_spec_from(cv);
  c.n_grains = static_cast<std::size_t>(cv.integer("n_grains"));
  c.threads = static_cast<int>(cv.integer("threads"));
  c.curves = static_cast<std::size_t>(cv.integer("curves"));
  c.confidence = cv.real("confidence");
  c.values = {gv, bv, cv};
  return c;
}

} // namespace clastic::dem
