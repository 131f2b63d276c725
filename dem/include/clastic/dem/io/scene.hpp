// DEM scenes: a YAML file -> a configured System and its run controls (docs/dem-scenes.md).
//
// Top-level sections, each read against a declared table (`clastic params`):
//   particles  (required) from a CSV file, an inline list, or generated at random in a box
//   contact    (required) the contact law (linear: kn, ks, mu, viscous damping; hertz_mindlin)
//   bonds      contact bonds between every pair closer than a gap (PFC contact bonds)
//   walls      list of planar walls, each velocity- or stress-controlled
//   periodic   fully periodic cell, per-axis strain rate or stress control
//   damping    local damping alpha
//   gravity    body force
//   time       dt or automatic dt, density scaling, Verlet skin
//   run        steps, measure/snapshot/checkpoint cadence
// An effect is enabled only when its section is present.
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/core/params.hpp"
#include "clastic/dem/engine/system.hpp"

#include <memory>
#include <string>
#include <vector>

namespace clastic::dem {

/// What the run loop does, from the `run` section.
struct RunControl {
  long n_steps = 0;
  long measure_every = 100;
  long snapshot_every = 0;       ///< 0: no snapshots
  long checkpoint_every = 0;     ///< 0: not by step count
  double checkpoint_minutes = 0; ///< 0: not by wall-clock time
  long progress_every = 0;       ///< 0: automatic
};

struct Scene {
  System system; ///< configured; init() not yet called
  RunControl run;
  std::vector<ParamValues> values; ///< every table read, for the record's /parameters
  std::string name;                ///< input file name
  std::string text;                ///< input text (checkpoints check they resume the same scene)
  /// A fixed time step (time.dt > 0 without density scaling), checked by init_scene().
  struct FixedStep {
    double dt = 0; ///< 0: automatic or density scaling
    bool allow_unstable = false;
    SourceLocation where;
    std::string key;
  } fixed_dt;
};

/// Read and check a scene; throws InputError with file:line, key, value and what is allowed.
[[nodiscard]] Scene read_scene(const InputFile& input);

/// sc.system.init(), then refuse a fixed time step above the initial state's critical step
/// (InputError at time.dt) unless time.allow_unstable_dt is set. A resumed run skips this.
void init_scene(Scene& sc);

/// The declared tables of a scene, for `clastic params`.
const ParamTable& scene_particles_param_table();
const ParamTable& scene_generate_param_table();
const ParamTable& scene_contact_param_table();
const ParamTable& scene_bonds_param_table();
const ParamTable& scene_wall_param_table();
const ParamTable& scene_periodic_param_table();
const ParamTable& scene_damping_param_table();
const ParamTable& scene_gravity_param_table();
const ParamTable& scene_time_param_table();
const ParamTable& scene_run_param_table();

} // namespace clastic::dem
