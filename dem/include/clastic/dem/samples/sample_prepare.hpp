// Preparing a soil sample of crushable grains as the seed paper does (section 3 of the paper,
// "An aggregate of agglomerates"; docs/soil-samples.md):
//
//   1. placement: n "exo-spheres" of diameter D_exo = exo_ratio D put at random, without overlap,
//      in a cubic box of six walls whose volume gives the target macro void ratio e0 with the
//      grains counted as spheres of D: L^3 = (1 + e0) n pi D^3 / 6. Random sequential placement
//      jams near a solid fraction of 0.38 (Widom 1966; Feder 1980), so where D_exo spheres would
//      fill more than `placement_fraction` of the box they are placed smaller, at that fraction;
//   2. expansion: their diameter grows linearly to D_exo (PFC radius expansion) with the
//      contact law of the paper's preparation (shear stiffness and friction zero, normal
//      stiffness x stiffness_factor), then the assembly is cycled to equilibrium under local
//      damping; the centres are kept;
//   3. replacement: each exo-sphere becomes an agglomerate (grain.hpp), randomly rotated, with
//      its bond strengths (grain_strength.hpp), grain i from seed population_seed(seed, i), the
//      same grain as grain i of a `clastic crush` population with that seed; the assembly is
//      cycled with the walls fixed and bond strengths x bond_factor, so that the overlaps left
//      by the exo-spheres relax without breaking bonds;
//   4. initial stress: the strengths are set to their values, the contact law to the grains'
//      own (kn, ks, friction); with initial_stress 0 (the paper's setting: its sample sat in the
//      e0 box with no initial stress) the walls stay fixed at the e0 box, so e = e0 exactly;
//      with initial_stress > 0 the six walls follow servos to it until every wall is within
//      stress_tolerance of it. The walls move: with e_control none e is then the e reached, not
//      e0; with e_control friction (the default) stage 4 is repeated from a copy of the
//      stage-3 state, its grains moved apart to a looser box (compaction_dilation), at
//      compaction frictions mu_c searched (sample_e_control.hpp), each followed by the grains'
//      friction restored and a new equilibrium at the stress, until e = e0 within e_tolerance.
// Equilibrium (every stage) needs both (docs/soil-samples.md, "Equilibrium"):
//  - forces: the mean resultant ball force over max(mean contact force, kn kinetic_tolerance d)
//    below `tolerance`: Itasca's unbalanced force ratio (measures.hpp) where the contacts carry
//    load, and the force of an overlap of kinetic_tolerance d as the scale where they carry
//    almost none (a loose sample has no force scale of its own: there the plain ratio stays
//    at 0.05-0.1 while every force decays towards zero, and with no contact it is 0 and says
//    nothing);
//  - motion: the kinetic energy below that of the whole mass moving at
//    v_ref = kinetic_tolerance d / dt (d the ball diameter, dt the time step): local damping
//    does not slow a ball that feels no force, so this tells a sample at rest from grains
//    still flying. In stage 4, where bonds break, a ball may be left with nothing that can
//    act on its spin (remove_unresisted_spin below): that spin is removed at every check, as it
//    would otherwise keep the kinetic energy above the bound for ever.
//
// Deterministic: every random draw comes from a seeded sub-stream (random.hpp) and the engine's
// steps do not depend on the thread count, so the same input gives the same sample bit for bit.
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/core/params.hpp"
#include "clastic/dem/grains/grain.hpp"
#include "clastic/dem/grains/grain_strength.hpp"
#include "clastic/dem/samples/sample.hpp"
#include "clastic/dem/samples/sample_e_control.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace clastic {
class RecordWriter;
}

namespace clastic::dem {

/// The `sample` section (sample_params.cpp).
struct SampleSpec {
  std::int32_t n_grains = 159;
  double e0 = 0.5;                 ///< target macro void ratio [-]
  double exo_ratio = 0.95;         ///< D_exo / D [-]
  double placement_fraction = 0.3; ///< largest solid fraction of random placement [-]
  long placement_attempts = 1000;  ///< random tries per exo-sphere before giving up
  double stiffness_factor = 100;   ///< exo-sphere kn / grain kn [-]
  long expansion_steps = 5000;     ///< steps over which D grows to D_exo
  double bond_factor = 1e6;        ///< strong-bond strengths / final strengths [-]
  double relax_friction = 0.0;     ///< ball friction while the strong bonds relax [-]
  double relax_drag = 0.0; ///< background drag rate while the strong bonds relax [1/s] (0: none)
  double relax_stiffness_start = 1e-3; ///< contact kn / grain kn at the start of the relaxation
  long relax_steps = 10000;            ///< steps over which the contact kn grows to grain kn
  double initial_stress = 1e5;         ///< isotropic servo target [Pa]
  double stress_tolerance = 0.02;      ///< |sigma_wall - target| / target at the end [-]
  double tolerance = 5e-3;             ///< unbalanced force ratio of equilibrium [-]
  double kinetic_tolerance = 1e-7;     ///< rest scale: v_ref dt / d, force floor / (kn d) [-]
  long check_every = 200;              ///< steps between equilibrium checks
  long max_steps = 2000000;            ///< per stage; a stage that does not converge is reported
  double damping = 0.7;                ///< local damping alpha [-]
  double dt_safety = 0.8;              ///< time step / critical step [-]
  double wall_friction = 0.0;          ///< wall-ball friction [-]
  double servo_alpha = 0.5;            ///< servo relaxation factor [-]
  double servo_velocity = 1.0;         ///< servo velocity cap [m/s]
  /// How e0 is met at initial_stress > 0 (docs/soil-samples.md, "e0 under an initial stress"):
  /// Friction, the compaction friction search (sample_e_control.hpp) from the stage-3 state
  /// dilated by compaction_dilation; None, the servo walls from the e0 box at the grains'
  /// friction (e is wherever that compaction stops).
  enum class EControl { Friction, None };
  EControl e_control = EControl::Friction;
  double e_tolerance = 0.005;           ///< |e - e0| of the friction control [-]
  double compaction_dilation = 1.3;     ///< start box volume / e0 box volume [-]
  double compaction_friction_max = 0.5; ///< upper end of the compaction friction bracket [-]
  long compaction_evaluations = 12;     ///< compactions at most in the search
};

/// Everything `clastic prepare` reads: sections grain, bond_strength, sample.
struct PrepareSetup {
  GrainSpec grain;
  BondStrengthSpec bonds;
  SampleSpec sample;
  std::uint64_t seed = 1;
  std::string input; ///< the input text (provenance)
  std::vector<ParamValues> values;
  /// Engine loops run threaded from this many balls or bonds (0: the engine default); the
  /// result does not depend on it (tests force threading on small samples with it).
  std::size_t min_parallel = 0;
};
[[nodiscard]] PrepareSetup read_prepare_setup(const InputFile& input);
const ParamTable& sample_param_table();

/// The cube edge that gives macro void ratio e0 with n grains of bounding diameter D [m].
[[nodiscard]] double box_edge_for(std::int32_t n_grains, double grain_diameter, double e0);

/// Step 1: centres of n spheres of diameter `diameter`, none closer than `diameter` to another
/// and none closer than diameter/2 to a face of the cube [0, edge]^3, by random sequential
/// addition on a cell grid of cells >= diameter (each try looks at 27 cells: linear cost).
/// NumericalError when a sphere finds no place in `attempts` tries.
[[nodiscard]] std::vector<Vec3> place_spheres(std::int32_t n, double diameter, double edge,
                                              std::uint64_t seed, long attempts);

/// The kinetic-energy bound of the equilibrium criterion: M v_ref^2 / 2 with M the sum of the
/// balls' (inertial) masses and v_ref = kinetic_tolerance d / dt, d the ball diameter [J].
[[nodiscard]] double kinetic_energy_limit(const System& s, double d, double kinetic_tolerance);

/// Spin that nothing resists, set to zero; returns the rotational energy removed [J]. A ball's
/// spin is resisted only by its interactions that carry a tangential force: intact bonds with
/// ks > 0, touching contacts where the law has ks > 0 and mu > 0 (tangential on), touching walls
/// with ks > 0 and mu > 0. Without any, the whole spin is removed; with all of them along one
/// normal n, its component along n (a twist about a lone bond or contact, n x w = 0); else
/// nothing. No force of the next step changes (the removed part enters none), but local damping,
/// which acts through the torque, can never slow it, so left alone it holds the kinetic energy
/// of the at-rest criterion above its bound for ever. Stage 4 applies it at every check. Uses
/// the pair list of the last init() or step().
double remove_unresisted_spin(System& s);

/// One stage of the preparation, for the summary and the record.
struct StageReport {
  std::string name; ///< placement, expansion, strong_bonds, initial_stress
  long steps = 0;
  bool converged = false;
  double unbalanced = 0;     ///< at the end
  double seconds = 0;        ///< wall time
  long bonds_broken = 0;     ///< during the stage
  double residual = 0;       ///< the equilibrium force measure at the end (above) [-]
  double kinetic_energy = 0; ///< at the end [J]
  double kinetic_limit = 0;  ///< the criterion's bound M v_ref^2 / 2 at the end [J]
};

/// One equilibrium check (every check_every steps) of any stage.
struct PrepareHistory {
  std::vector<double> stage, step, time, unbalanced, e_macro, pressure, kinetic_energy;
  std::vector<double> sigma_wall;   ///< six per row, BoxWall order
  std::vector<double> bonds_broken; ///< since the start of stage 3
};

struct PreparedSample {
  Sample sample;
  std::vector<StageReport> stages;
  PrepareHistory history;
  std::vector<Vec3> exo_centres; ///< stored after stage 2
  double exo_diameter = 0;       ///< D_exo [m]
  double placement_diameter = 0; ///< diameter at placement [m]
  double edge0 = 0;              ///< box edge at e0 [m]
  double edge_start = 0;         ///< box edge the compactions start from [m] (edge0 without)
  /// e_control friction at initial_stress > 0: every evaluation of the compaction friction
  /// search and the one kept (the sample is its state); empty otherwise.
  CompactionSearch compaction;
  std::size_t n_bonds = 0;
  std::vector<double> normal_strength, shear_strength; ///< the scheme's values, bond order
  SampleContacts contacts;                             ///< of the prepared sample
};

/// Called after every equilibrium check with the history so far (its last row is the check).
using PrepareProgress = std::function<void(const PrepareHistory&)>;

/// Called after every evaluation of the compaction friction search (e_control friction).
using CompactionProgress = std::function<void(const CompactionEvaluation&)>;

/// Run the four steps. With e_control friction at initial_stress > 0, an e0 that the search's
/// bracket does not reach is an InputError at sample.e0 naming e at both ends of the bracket.
[[nodiscard]] PreparedSample prepare_sample(const PrepareSetup& setup,
                                            const PrepareProgress& progress = {},
                                            const CompactionProgress& on_evaluation = {});

/// Record layout (docs/soil-samples.md): /summary, /stages, /series, /exo, /final.
void write_prepare_record(RecordWriter& w, const PrepareSetup& setup, const PreparedSample& p);

} // namespace clastic::dem
