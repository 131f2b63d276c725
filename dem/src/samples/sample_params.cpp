// The declared `sample` section of `clastic prepare` (docs/soil-samples.md, docs/parameters.md)
// and the reading of a preparation input: sections grain, bond_strength, sample.
#include "clastic/dem/samples/sample_prepare.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace clastic::dem {

const ParamTable& sample_param_table() {
  static const ParamTable t(
      "sample",
      "Soil sample preparation (seed paper section 3; docs/soil-samples.md): exo-spheres placed "
      "at random in a cubic walled box of macro void ratio e0, expanded and cycled with the "
      "preparation contact law, replaced by randomly rotated agglomerates cycled under strong "
      "bonds, then brought by servo walls to an isotropic initial stress.",
      {
          integer("n_grains", 159, 1, 1000000, "grains in the sample (paper: 159 for 1D, 389)"),
          positive("e0", "-", 0.5,
                   "target macro void ratio, grains as solid spheres of their bounding diameter "
                   "D: sets the box edge L^3 = (1 + e0) n pi D^3 / 6"),
          real("exo_ratio", "-", 0.95, 0.0, 1.0,
               "exo-sphere diameter / D (paper: slightly smaller than the grains)", true, false),
          real("placement_fraction", "-", 0.3, 0.0, 0.38,
               "largest exo-sphere solid fraction of the random placement; denser targets are "
               "placed smaller and expanded (random addition jams near 0.38)",
               true, false),
          integer("placement_attempts", 1000, 1, 100000000,
                  "random tries per exo-sphere before the placement gives up"),
          positive("stiffness_factor", "-", 100,
                   "exo-sphere (and wall) contact stiffness / the grains' during the expansion "
                   "(grain.kn; Young's modulus for law hertz_mindlin; paper: 100)"),
          integer("expansion_steps", 5000, 1, 100000000,
                  "time steps over which the exo-sphere diameter grows to exo_ratio D"),
          positive("bond_factor", "-", 1e6,
                   "bond strengths x this while the agglomerates relax (paper: very strong), "
                   "then set to their values"),
          real("relax_drag", "1/s", 0.0, 0.0, 1e30,
               "background viscous drag on every ball while the strong bonds relax (stage 3): a "
               "grain in flight, which no contact slows, loses its speed as exp(-rate t); 0: "
               "none (the seed paper's protocol; docs/soil-samples.md, \"Grains in flight\")"),
          real("relax_friction", "-", 0.0, 0.0, 10.0,
               "ball friction while the strong bonds relax (0: frictionless, with no shear "
               "stiffness, as the exo-spheres)"),
          real("relax_stiffness_start", "-", 1e-3, 0.0, 1.0,
               "contact and wall stiffness / the grains' (grain.kn, or Young's modulus) when the "
               "agglomerates replace the exo-spheres; it grows geometrically to 1 over "
               "relax_steps, so that the overlaps relax slowly",
               true, false),
          integer("relax_steps", 10000, 1, 100000000,
                  "time steps over which the contact stiffness grows to the grains'"),
          real("initial_stress", "Pa", 1e5, 0.0, 1e10,
               "isotropic stress the six servo walls bring the sample to; 0: the walls stay "
               "fixed at the box of e0 (the paper's sample, e = e0 with no initial stress)"),
          real("stress_tolerance", "-", 0.02, 0.0, 1.0,
               "end: every wall stress within this fraction of initial_stress", true, false),
          real("tolerance", "-", 5e-3, 0.0, 1.0,
               "equilibrium: mean ball force / max(mean contact force, kn kinetic_tolerance "
               "d) below this (the unbalanced ratio where contacts carry load)",
               true, false),
          real("kinetic_tolerance", "-", 1e-7, 0.0, 1.0,
               "rest scale: equilibrium needs the kinetic energy below M v_ref^2 / 2 (M the "
               "balls' mass, v_ref = kinetic_tolerance d / time step, d the ball diameter) and "
               "forces below those of an overlap kinetic_tolerance d where contacts carry less",
               true, false),
          integer("check_every", 200, 1, 100000000, "time steps between equilibrium checks"),
          integer("max_steps", 2000000, 1, 1000000000000L,
                  "time steps per stage at most; a stage that does not reach equilibrium is "
                  "reported as not converged"),
          real("damping", "-", 0.7, 0.0, 1.0, "local damping alpha (PFC)", true, true),
          real("dt_safety", "-", 0.8, 0.0, 1.0, "time step / critical time step", true, false),
          real("wall_friction", "-", 0.0, 0.0, 10.0, "wall-ball friction coefficient"),
          real("servo_alpha", "-", 0.5, 0.0, 1.0, "servo relaxation factor (PFC)", true, false),
          positive("servo_velocity", "m/s", 1.0, "servo wall velocity cap"),
          choice("e_control", {"friction", "none"}, "friction",
                 "how e0 is met at initial_stress > 0: friction, the compaction friction is "
                 "searched so that e = e0 within e_tolerance after the grains' friction is "
                 "restored; none, the servo walls close the e0 box at the grains' friction and e "
                 "is wherever that stops"),
          real("e_tolerance", "-", 0.005, 0.0, 1.0,
               "e_control friction: the final macro void ratio within this of e0", true, false),
          real("compaction_dilation", "-", 1.3, 1.0, 100.0,
               "e_control friction: the compactions start from the stage-3 state with its "
               "grains moved apart, rigidly, to a box of this x the e0 box volume (1 + e_start "
               "= this x (1 + e0)): the loosest e reachable is below e_start",
               true, false),
          real("compaction_friction_max", "-", 0.5, 0.0, 10.0,
               "e_control friction: upper end of the compaction friction bracket [0, this] (the "
               "paper's grain friction 0.5; above the grains' friction, restoring it lets "
               "contacts slide)",
               true, false),
          integer("compaction_evaluations", 12, 2, 1000,
                  "e_control friction: compactions at most in the search (the two ends of the "
                  "bracket, then bisection)"),
      });
  return t;
}

namespace {
SampleSpec sample_spec_from(const ParamValues& v) {
  SampleSpec s;
  s.n_grains = static_cast<std::int32_t>(v.integer("n_grains"));
  s.e0 = v.real("e0");
  s.exo_ratio = v.real("exo_ratio");
  s.placement_fraction = v.real("placement_fraction");
  s.placement_attempts = v.integer("placement_attempts");
  s.stiffness_factor = v.real("stiffness_factor");
  s.expansion_steps = v.integer("expansion_steps");
  s.bond_factor = v.real("bond_factor");
  s.relax_friction = v.real("relax_friction");
  s.relax_drag = v.real("relax_drag");
  s.relax_stiffness_start = v.real("relax_stiffness_start");
  s.relax_steps = v.integer("relax_steps");
  s.initial_stress = v.real("initial_stress");
  s.stress_tolerance = v.real("stress_tolerance");
  s.tolerance = v.real("tolerance");
  s.kinetic_tolerance = v.real("kinetic_tolerance");
  s.check_every = v.integer("check_every");
  s.max_steps = v.integer("max_steps");
  s.damping = v.real("damping");
  s.dt_safety = v.real("dt_safety");
  s.wall_friction = v.real("wall_friction");
  s.servo_alpha = v.real("servo_alpha");
  s.servo_velocity = v.real("servo_velocity");
  s.e_control =
      v.text("e_control") == "none" ? SampleSpec::EControl::None : SampleSpec::EControl::Friction;
  s.e_tolerance = v.real("e_tolerance");
  s.compaction_dilation = v.real("compaction_dilation");
  s.compaction_friction_max = v.real("compaction_friction_max");
  s.compaction_evaluations = v.integer("compaction_evaluations");
  return s;
}
} // namespace

PrepareSetup read_prepare_setup(const InputFile& input) {
  const Section root = input.root();
  root.only_keys({"grain", "bond_strength", "sample"});
  PrepareSetup p;
  const auto gv = root.child("grain").read(grain_param_table());
  p.grain = grain_spec_from(gv);
  p.seed = static_cast<std::uint64_t>(gv.integer("seed"));
  p.bonds = bond_strength_spec_from(root.child("bond_strength"));
  const auto bv = root.child("bond_strength").read(bond_strength_param_table(), {"factors"});
  const auto sv = root.child("sample").read(sample_param_table());
  p.sample = sample_spec_from(sv);
  // The exo-spheres at full size must fit the box one beside another at least; beyond the
  // densest packing of spheres (pi / sqrt(18) = 0.7405, Hales 2005) no expansion can place them.
  const double phi = (1.0 / (1.0 + p.sample.e0)) * std::pow(p.sample.exo_ratio, 3);
  const double densest = std::numbers::pi / std::sqrt(18.0);
  sv.require(phi < densest, "e0",
             fmt::format("exo-spheres of exo_ratio {} at e0 = {} would fill {:.3f} of the box, "
                         "more than the densest packing of spheres",
                         p.sample.exo_ratio, p.sample.e0, phi),
             fmt::format("e0 > {:.4f} for exo_ratio {} (solid fraction exo_ratio^3 / (1 + e0) "
                         "< 0.7405)",
                         std::pow(p.sample.exo_ratio, 3) / densest - 1.0, p.sample.exo_ratio));
  p.input = input.text();
  p.values = {gv, bv, sv};
  return p;
}

} // namespace clastic::dem
