#include "clastic/core/glossary.hpp"
#include "clastic/core/params.hpp"

#include <fmt/format.h>

namespace clastic {

// Add new names here, one line each, before a module writes them. Names are short, lowercase,
// with the symbol used in the literature (Muir Wood 1990 for soil mechanics, PFC for DEM).
const std::vector<GlossaryEntry>& glossary() {
  constexpr Storage I = Storage::Integer, T = Storage::Text; // the rest: Storage::Real
  static const std::vector<GlossaryEntry> g = {
      // --- time and steps
      {"step", "-", "output step index (element test increment or DEM cycle)", I},
      {"time", "s", "simulated time"},
      {"wall_time", "s", "wall-clock time since the run started"},
      // --- stress invariants and components (compression positive)
      {"p", "Pa", "mean effective stress (s1 + s2 + s3) / 3"},
      {"q", "Pa", "deviator stress sqrt(3 J2); triaxial: s1 - s3"},
      {"eta", "-", "stress ratio q / p"},
      {"u", "Pa", "excess pore pressure (undrained tests)"},
      {"sigma_1", "Pa", "major principal (or axial) effective stress"},
      {"sigma_2", "Pa", "intermediate principal effective stress"},
      {"sigma_3", "Pa", "minor principal (or radial) effective stress"},
      {"sigma", "Pa", "stress tensor, Voigt order xx yy zz yz xz xy, per step (rows)"},
      {"sigma_v", "Pa", "vertical stress"},
      {"sigma_h", "Pa", "horizontal stress"},
      {"sigma_a", "Pa", "axial effective stress (element test: x)"},
      {"sigma_r", "Pa", "radial effective stress (element test: mean of y and z)"},
      {"k0", "-", "coefficient of earth pressure at rest sigma_h / sigma_v"},
      // --- strains (compression positive, engineering shear in Voigt)
      {"eps_v", "-", "volumetric strain e1 + e2 + e3"},
      {"eps_q", "-", "deviatoric (shear) strain; triaxial: 2/3 (e1 - e3)"},
      {"eps_a", "-", "axial strain"},
      {"eps_r", "-", "radial strain"},
      {"eps_1", "-", "principal strain 1 (axial in triaxial)"},
      {"eps_2", "-", "principal strain 2"},
      {"eps_3", "-", "principal strain 3"},
      {"eps", "-", "strain tensor, Voigt order xx yy zz yz xz xy (engineering shear), per step"},
      {"eps_v_p", "-", "plastic volumetric strain"},
      {"eps_q_p", "-", "plastic deviatoric strain"},
      // --- state
      {"e", "-", "void ratio"},
      {"v", "-", "specific volume 1 + e"},
      {"pc", "Pa", "preconsolidation pressure (size of the MCC ellipse on the p axis)"},
      {"yielding", "-",
       "1 where the step ended on the yield surface, else 0 (FE final/: per cell, the fraction of "
       "its quadrature points)"},
      {"iterations", "-", "local (return mapping) or global Newton iterations in the step", I},
      {"substeps", "-", "substeps taken by the explicit integrator in the step", I},
      {"cuts", "-", "step cut-backs (halvings) before the increment was accepted", I},
      {"stage", "-", "element-test stage index per step (-1: initial state)", I},
      {"stage_type", "-", "element-test stage kind per stage (isotropic, drained_triaxial, ...)",
       T},
      {"stage_status", "-", "element-test stage outcome: 0 completed, 1 stalled, 2 failed", I},
      {"stage_message", "-", "why an element-test stage stopped (empty when completed)", T},
      {"status", "-", "a study stage's outcome in words: ran, resumed or cached", T},
      // --- DEM
      {"breakage", "-", "fraction of bonds broken"},
      {"bonds_intact", "-", "number of intact bonds", I},
      {"bonds_broken", "-", "number of broken bonds", I},
      {"coordination", "-", "mean contacts per ball"},
      {"n_contacts", "-", "number of contacts", I},
      {"n_grain_contacts", "-", "number of touching ball pairs of two different grains", I},
      {"n_wall_contacts", "-", "number of ball-wall contacts, all walls", I},
      {"residual_force", "-",
       "preparation equilibrium measure: mean ball force / max(mean contact force, kn "
       "kinetic_tolerance d)"},
      {"kinetic_energy_limit", "J",
       "equilibrium bound on the kinetic energy: ball mass x (kinetic_tolerance d / dt)^2 / 2"},
      {"porosity", "-", "porosity of the sample"},
      {"e_macro", "-", "macro void ratio with grains as solid spheres of diameter D"},
      {"e_compaction", "-",
       "macro void ratio at the end of a preparation's servo compaction, before the grains' "
       "friction is restored"},
      {"compaction_friction", "-",
       "ball friction coefficient during a preparation's servo compaction (e0 control)"},
      {"e_ball", "-", "ball-level void ratio"},
      {"box_size", "m", "edge lengths of the walled sample box x y z"},
      {"stage_name", "-", "name of a preparation or protocol stage", T},
      {"steps", "-", "time steps taken (in a stage)", I},
      {"converged", "-", "1 where a stage met its equilibrium criterion, else 0", I},
      {"normal_strength", "N", "tensile (normal) strength of a contact bond"},
      {"shear_strength", "N", "shear strength of a contact bond"},
      {"unbalanced", "-", "unbalanced force ratio (mean residual force / mean contact force)"},
      {"inertial_number", "-",
       "inertial number I = strain rate x D sqrt(rho / p) (quasi-static below 1e-3)"},
      {"p_lw", "Pa", "mean stress of the Love-Weber tensor (contacts, bonds, wall contacts)"},
      {"q_lw", "Pa", "deviator s_zz - (s_xx + s_yy) / 2 of the Love-Weber tensor"},
      {"stop_reason", "-",
       "which stop criterion ended a stage (axial_strain, breakage, target, ...)", T},
      {"first_row", "-", "first row of a stage in its series", I},
      {"last_row", "-", "last row of a stage in its series", I},
      {"kinetic_energy", "J", "translational plus rotational kinetic energy"},
      {"strain_energy", "J", "elastic energy stored in contacts and bonds"},
      {"boundary_work", "J", "work done by walls and the periodic cell"},
      {"friction_dissipation", "J", "energy dissipated by sliding friction"},
      {"damping_dissipation", "J", "energy dissipated by local and viscous damping"},
      {"viscous_dissipation", "J", "energy dissipated by viscous contact dashpots (DEM run)"},
      {"body_work", "J", "work done by body forces (gravity)"},
      {"dt", "s", "time step"},
      {"n_rebuilds", "-", "neighbour-list rebuilds so far", I},
      {"sigma_wall", "Pa", "normal stress on each wall, per step (rows) x wall (columns)"},
      {"sigma_wall_lw", "Pa",
       "Love-Weber normal stress along each wall's normal, wall contacts included, per step x "
       "wall"},
      {"sigma_wall_difference", "-",
       "(wall stress - Love-Weber stress) / |Love-Weber|, per step x wall"},
      {"bond_alive", "-", "per bond: 1 intact, 0 broken", I},
      {"force", "N", "force"},
      {"displacement", "m", "displacement"},
      {"position", "m", "position x y z"},
      {"ball_id", "-",
       "ball identifier; n x 2 for ball pairs (bonds, breaks: ball i, ball j per row)", I},
      {"grain_id", "-", "grain (agglomerate) identifier", I},
      {"mode", "-", "break mode: 0 tensile, 1 shear", I},
      {"peak_force", "N", "peak platen force"},
      {"strength", "Pa", "characteristic grain stress F / d^2"},
      {"weibull_modulus", "-", "Weibull modulus m of grain strengths"},
      {"weibull_scale", "Pa", "Weibull characteristic strength sigma0 (survival 1/e)"},
      {"weibull_modulus_ci", "-", "confidence interval [low, high] of the Weibull modulus"},
      {"weibull_scale_ci", "Pa", "confidence interval [low, high] of sigma0"},
      {"r_squared", "-", "coefficient of determination of a straight-line fit"},
      {"survival_probability", "-", "survival probability P_s (rank estimate i / (N + 1))"},
      {"peak_displacement", "m", "platen travel at the peak force"},
      {"initial_gap", "m", "platen gap at first contact (grain height along the load axis)"},
      {"n_fragments", "-", "connected pieces over the intact bonds", I},
      {"largest_fragment", "-", "balls in the largest connected piece", I},
      {"failed", "-", "1 where the test met its failure criterion, else 0", I},
      {"seed", "-",
       "random seed of a grain or sample (a 64-bit seed above 2^63 - 1 is stored as the int64 of "
       "the same bits: view as uint64)",
       I},
      {"force_upper", "N", "force on the upper platen, compression positive"},
      {"force_lower", "N", "force on the lower platen, compression positive"},
      {"radius", "m", "ball radius"},
      {"velocity", "m/s", "velocity x y z"},
      {"spin", "rad/s", "angular velocity x y z"},
      {"density", "kg/m^3", "ball material density"},
      {"box_lo", "m", "lower corner of the box x y z"},
      {"box_hi", "m", "upper corner of the box x y z"},
      {"periodic", "-", "per axis x y z: 1 periodic, 0 open", I},
      {"significand", "-",
       "integer s of numbers stored as exact decimals s x 10^e, each read as the nearest double "
       "(ball record)",
       I},
      {"exponent", "-",
       "decimal exponent e of numbers stored as s x 10^e (ball record; a zero's: 0 for +0, 1 for "
       "-0)",
       I},
      {"normal_force", "N", "normal force of a contact or bond, compression positive"},
      {"shear_force", "N", "magnitude of the shear force of a contact or bond"},
      {"bond_state", "-", "snapshot line: 0 contact, 1 intact bond, 2 contact where a bond broke",
       I},
      {"image", "-", "snapshot point: 1 where it is a periodic image drawn as a line end, else 0",
       I},
      // --- finite elements
      {"load", "N", "resultant load on a boundary"},
      {"settlement", "m", "displacement of a loaded boundary"},
      {"residual", "-", "global residual norm relative to the first"},
      {"dofs", "-", "number of degrees of freedom", I},
      {"yielded_fraction", "-", "volume fraction of quadrature points on the yield surface"},
      {"cutbacks", "-", "load-step cut-backs before the step converged", I},
      {"load_factor", "-",
       "the finite-element loading's pseudo-time: boundary loads and prescribed paths are "
       "evaluated at this value, from 0 to load_factor_end"},
      {"control_pressure", "Pa",
       "pressure of each FE stress-path control on its faces (compression positive), per step "
       "(rows) x control (columns)"},
      // --- calibration
      {"objective", "-", "objective function value"},
      {"theta", "-", "fitted parameter vector"},
      {"covariance", "-", "covariance of the fitted parameters (their units squared)"},
      {"parameter_name", "-", "name of a fitted parameter (as in the material table)", T},
      {"estimate", "-", "fitted value of a parameter (its own unit)"},
      {"lower", "-", "lower end of a 95 % interval (the parameter's unit)"},
      {"upper", "-", "upper end of a 95 % interval (the parameter's unit)"},
      {"standard_error", "-", "standard error of a fitted parameter (its unit)"},
      {"correlation", "-", "correlation matrix of the fitted parameters"},
      {"start_value", "-",
       "free parameter values where a local optimisation started (fractions for fraction_of "
       "parameters)"},
      {"evaluations", "-", "objective evaluations (forward runs over all paths)", I},
      {"method", "-", "optimisation method of a start (bobyqa, sbplx, crs2+bobyqa)", T},
      {"warning", "-", "what the data cannot pin, in words", T},
      // --- studies (docs/study.md)
      {"stage_kind", "-", "a study stage's command: prepare, crush, lab, calibrate, specimen, fem",
       T},
      {"key", "-", "a study stage's key: hash of its input, its upstream keys and the version", T},
      {"record", "-", "path of a record, relative to the study folder", T},
      {"folder", "-", "path of a stage's folder, relative to the study folder", T},
      {"cpu_time", "s", "CPU time of a process (user + system)"},
      {"run", "-", "a study's laboratory run by name", T},
      {"path", "-", "a laboratory path (stage or probe) by name", T},
      {"model", "-",
       "the model of a comparison: a fit's element test, or fem_<fit> for the FE specimen", T},
      {"quantity", "-", "the name of a compared quantity (p, q, eps_v, ...)", T},
      {"rms", "(quantity)", "root mean square of model - DEM over a path's rows"},
      {"max_abs", "(quantity)", "largest |model - DEM| over a path's rows"},
  };
  return g;
}

const GlossaryEntry* glossary_find(const std::string& name) {
  for (const auto& e : glossary())
    if (e.name == name) return &e;
  return nullptr;
}

const char* storage_name(Storage s) {
  switch (s) {
  case Storage::Integer:
    return "int64";
  case Storage::Text:
    return "string";
  case Storage::Real:
    break;
  }
  return "float64";
}

std::string glossary_markdown() {
  std::string out = "| name | unit | stored as | meaning |\n|---|---|---|---|\n";
  for (const auto& e : glossary())
    out += fmt::format("| `{}` | {} | {} | {} |\n", e.name, markdown_cell(e.unit),
                       storage_name(e.storage), markdown_cell(e.description));
  return out;
}

} // namespace clastic
