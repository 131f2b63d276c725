// `clastic lab FILE`: the laboratory input file, the run of its stages and the record
// (docs/lab-tests.md). Sections:
//   sample         where the sample comes from: a prepared sample file, or grains on a grid
//   grain, bond_strength   (grid samples) the grains and their bonds (docs/grains.md)
//   lab            walls, servo, cadence, threads
//   stages         a list, run in order; each item has `type` (oedometer, isotropic, probe, fan)
//                  and a `stop` mapping; a fan (a list of probes from the same state) ends it.
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/params.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/lab/lab.hpp"

#include <optional>
#include <string>
#include <vector>

namespace clastic::dem {

struct LabSetup {
  std::string sample_file; ///< a prepared sample (write_sample); "" : a grid sample
  /// A `bond_strength` section beside sample.file: the sample's bond strengths are redrawn from
  /// it (redraw_bond_strengths), so that one packing serves several bond schemes.
  std::optional<BondStrengthSpec> strength_override;
  GridSampleSpec grid;
  LabControl control;
  int threads = 0;                 ///< OpenMP threads of the fan (0: the default)
  long checkpoint_every = 0;       ///< steps between checkpoints (0: off; lab_checkpoint.hpp)
  double checkpoint_minutes = 0;   ///< wall minutes between checkpoints (0: off)
  std::vector<Stage> stages;       ///< before the fan
  std::string fan_name;            ///< "" : no fan
  std::vector<Stage> fan;          ///< the fan's probes, each a Probe stage
  std::vector<ParamValues> values; ///< for the record's /parameters
};

[[nodiscard]] LabSetup read_lab_setup(const InputFile& input);

/// Replace every bond strength of `s` by a fresh draw from `spec`, as `clastic prepare` draws
/// them: grain i's bonds, in their order in the bond list, get
/// draw_bond_strengths(spec, n_i, population_seed(s.seed, i)), n_i its bond count. The same
/// sample seed and scheme give the strengths a preparation with that scheme gives (the packing
/// with initial_stress 0 does not depend on the strengths). IoError when a bond is already
/// broken or belongs to no grain (a tested state: the redraw would be meaningless).
void redraw_bond_strengths(Sample& s, const BondStrengthSpec& spec);

/// Tables of the laboratory input, in documentation order (for `clastic params`).
[[nodiscard]] std::vector<const ParamTable*> lab_param_tables();

struct LabRun {
  LabSeries series; ///< every stage before the fan, one series
  std::vector<StageResult> stages;
  std::vector<ProbeResult> probes; ///< the fan, in input order
  double fan_seconds = 0;          ///< wall time of the whole fan (this session)
  bool complete = true;            ///< false: ended by LabCheckpoints::stop_at_step (no record)
  long resumed_at = -1;            ///< the step a resumed run continued from (-1: not resumed)
};

struct LabCheckpoints;

/// The sample the setup names (read or built), with the laboratory walls configured.
[[nodiscard]] Sample lab_sample(const LabSetup& setup);

/// Run the stages, then the fan. `log` (may be null) reports each stage's end, its progress with
/// ETA, and each checkpoint written. With `ck`, checkpoints are written on its cadence (on MPI
/// rank 0 before the fan; by each probe's own thread in the fan); with `resume` (a checkpoint
/// path) the run continues from that checkpoint (lab_checkpoint.hpp).
[[nodiscard]] LabRun run_lab(const LabSetup& setup, Sample& sample, const Log* log,
                             const LabCheckpoints* ck = nullptr, const std::string& resume = {});

/// Record layout (docs/lab-tests.md): /series/*, /stages/*, /breaks/*, and per probe of the fan
/// /probes/<name>/series/* and /probes/<name>/breaks/* with the probe's attributes.
void write_lab_record(RecordWriter& w, const LabSetup& setup, const Sample& sample,
                      const LabRun& run);

} // namespace clastic::dem
