// `clastic study FILE.yaml` (docs/study.md): one input describes a study from grains to
// continuum: the sample (prepared, or a sample file), the DEM laboratory runs, the calibrations
// and the continuum comparisons. Each stage runs as its own `clastic` process in its own folder
// named by a key of its inputs, its upstream stages' keys and the program version, so that a
// rerun after an edit runs only the stages the edit reaches, a killed study resumes (the DEM
// stages from their checkpoints) and a corrupt or foreign cache entry is rerun with a warning.
// Independent stages run concurrently (`study.jobs` slots on one machine; under mpirun the
// stages of each wave are shared among the ranks). The study record (`study.h5`) holds the
// stages' costs, the fitted parameters, every DEM path beside each fitted model's element test
// and the FE specimen, and the error table; `clastic-plot report` turns it into one HTML page.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace clastic {
class InputFile;
class Log;
} // namespace clastic

namespace clastic::calibration {
struct Path;
} // namespace clastic::calibration

namespace clastic::study {

enum class StageKind { Prepare, Crush, Lab, Calibrate, Specimen, Fem };
const char* kind_name(StageKind k);

/// One stage: a `clastic` subcommand on an input written into the stage's folder.
struct Stage {
  StageKind kind = StageKind::Lab;
  std::string name;    ///< unique within its kind (the lab run's, the fit's, ...)
  std::string section; ///< the study's key path of its input ("lab.isotropic"); empty: generated
  /// The stage input as text (line-preserving extract of the study file, docs/study.md);
  /// empty for inputs generated when the upstream stages are done (specimens).
  std::string text;
  std::string canonical;         ///< the input's canonical YAML (what the key hashes)
  std::vector<std::size_t> deps; ///< upstream stages (indices)
  int threads = 1;               ///< slots it takes (a fan's probes run on threads)
  int body_indent = 0;           ///< column of the body's keys (injected lines use it)
  bool own_sample = false;       ///< lab: the run names its own sample file
  std::string fit;               ///< specimen, fem: the calibration it uses
  std::string run, path;         ///< specimen: the DEM path it replays
  std::string key;               ///< hex key (set by run_study)
  [[nodiscard]] std::string id() const { return std::string(kind_name(kind)) + ":" + name; }
};

/// The deal.II specimen on chosen DEM paths with each chosen fit (docs/study.md).
struct SpecimenSpec {
  std::vector<std::string> paths; ///< "run/path"
  std::vector<std::string> fits;
  int increments = 100; ///< FE load increments (load_step = 1 / increments)
};

struct StudySpec {
  std::string file; ///< the study input (absolute)
  std::string name;
  int jobs = 0;                  ///< concurrent slots (0: the machine's cores)
  double checkpoint_minutes = 2; ///< DEM stages' checkpoints
  long checkpoint_every = 0;     ///< and/or every so many time steps (testing)
  std::string sample_file;       ///< an existing sample (no prepare stage)
  std::vector<Stage> stages;
  std::vector<std::string> lab_runs, fits;
  /// Laboratory runs given as records (`lab: {NAME: {record: FILE}}`): no stage runs them.
  std::map<std::string, std::string> run_records;
  int increments = 200; ///< element-test replay increments
  double p_min = 1e5;   ///< paths are compared from their first row at this p
  SpecimenSpec specimen;
};

/// Reads and checks a study input: file:line errors for every study key, each stage's input
/// read by its own command's reader where it does not need upstream results.
StudySpec read_study(const InputFile& input);

struct StudyOptions {
  std::string out_dir;   ///< the study folder
  std::string exe;       ///< the `clastic` executable the stages run
  std::string plot_tool; ///< `clastic-plot` (empty: no report)
  int jobs = 0;          ///< override study.jobs
  bool quiet = false;
  /// Testing: stop the study (as if killed, no record) once this stage has run this many
  /// seconds; "" none.
  std::string kill_stage;
  double kill_after_seconds = 0;
};

struct StageOutcome {
  std::string status; ///< ran, resumed, cached
  double wall_seconds = 0, cpu_seconds = 0;
  std::string dir;    ///< relative to the study folder
  std::string record; ///< its main HDF5 record, relative to the study folder
};

struct StudyResult {
  std::vector<StageOutcome> stages; ///< as spec.stages
  std::string record;               ///< study.h5
  std::string report;               ///< report.html ("" when not made)
  bool complete = true;             ///< false after kill_stage
};

/// Runs (or reuses) every stage, then the comparison, the study record and the report.
StudyResult run_study(StudySpec& spec, const StudyOptions& opt, const Log& log);

/// Replays every DEM path with each fit and reads each specimen: the study record's /compare,
/// /errors and /fits (study_compare.cpp). `dirs`: each stage's folder (absolute).
void write_comparison(const StudySpec& spec, const std::vector<std::string>& dirs,
                      const std::vector<StageOutcome>& outcomes, const std::string& out_dir,
                      const InputFile& input, const std::string& command_line);

/// The fem input of a specimen stage: the axisymmetric specimen from the DEM path's start
/// state, driven like the DEM path, with the fitted material (study_compare.cpp).
std::string specimen_input(const Stage& st, const std::string& lab_record,
                           const std::string& material_yaml, const std::string& fit_input,
                           const std::string& study_file, int increments, double p_min);

/// A path from its first row at `p_min` or above (the part of a test before any force acts
/// between grains is left out): strains from there, its start state there, the history's
/// largest p kept. False when no two rows reach p_min.
bool rebase(calibration::Path& path, double p_min);

/// 64-bit FNV-1a of a byte string (stage keys, cache checksums).
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 0xcbf29ce484222325ULL);

} // namespace clastic::study
