// Laboratory protocols on a prepared soil sample in a box of six rigid walls (seed paper
// sections 4-5; docs/lab-tests.md).
//
// Axes: z is axial (sigma_1 of a triaxial path, the vertical of 1D compression), x and y are
// lateral. The walls are in BoxWall order (sample.hpp). Stresses are wall forces over the
// current face areas (the areas follow the box every step); strains are natural strains of
// the box edges, eps_a = ln(L0_a / L_a), compression positive, so that eps_v = e1 + e2 + e3
// = ln(V0 / V) exactly. Triaxial invariants (Muir Wood 1990; docs/lab-tests.md, Conventions):
//   p = (s_x + s_y + s_z) / 3,  q = s_z - (s_x + s_y) / 2,
//   eps_q = 2/3 (e_z - (e_x + e_y) / 2).
//
// Protocols (one Stage each, run in order on the same System; a Fan of probes may end the
// list and branches from the state the stages left):
//   oedometer   lateral walls and the bottom fixed, the top wall moves at a constant speed
//               (strain rate x the initial height);
//   isotropic   six servo walls, target ramped at `rate` to `pressure` (or to the largest
//               pressure so far / ocr), then held until equilibrium;
//   probe       a straight path in (p, q) from the state at its start along (dp, dq):
//               stress control: six servo walls, targets s1 = s1_0 + t (dp + 2/3 dq),
//                 s3 = s3_0 + t (dp - 1/3 dq), t ramped at `rate`;
//               strain control: the axial walls move at the strain rate, the lateral servo
//                 target follows the measured s1: s3 = s3_0 + (s1 - s1_0) (dp - dq/3) /
//                 (dp + 2 dq/3), which needs s1 to rise (dp + 2/3 dq > 0) and can follow a
//                 strength plateau that stress control cannot pass.
// Every stage stops at the first of its criteria (Stop), and records which.
#pragma once

#include "clastic/core/log.hpp"
#include "clastic/dem/engine/bonds.hpp"
#include "clastic/dem/grains/grain.hpp"
#include "clastic/dem/grains/grain_strength.hpp"
#include "clastic/dem/io/vtk.hpp"
#include "clastic/dem/samples/sample.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace clastic::dem {

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

/// How a breakage increment is counted from the start of a stage.
enum class BreakageCount {
  Points, ///< percentage points of all bonds: (B - B0) / N_bonds
  Intact, ///< fraction of the bonds intact at the start: (B - B0) / (N_bonds - B0)
};

/// Stop criteria of a stage; the first met wins. Strains and the breakage increment count from
/// the start of the stage; stresses are the wall measures. Checked at every measured row.
struct Stop {
  double axial_strain = kNoLimit;      ///< |eps_z - eps_z,0| >= this
  double volumetric_strain = kNoLimit; ///< |eps_v - eps_v,0| >= this
  double shear_strain = kNoLimit;      ///< |eps_q - eps_q,0| >= this
  double sigma_1 = kNoLimit;           ///< s_z >= this [Pa]
  double p_max = kNoLimit;             ///< p >= this [Pa]
  double p_min = -kNoLimit;            ///< p <= this [Pa]
  double q_max = kNoLimit;             ///< |q| >= this [Pa]
  double breakage_increment = kNoLimit;
  BreakageCount breakage_count = BreakageCount::Points;
  bool wall_contact_lost = false; ///< a wall has no contact with the sample
  long max_steps = 10'000'000;    ///< safety net
};

enum class StageKind { Oedometer, Isotropic, Probe };
enum class ProbeControl { Auto, Stress, Strain };

struct Stage {
  StageKind kind = StageKind::Isotropic;
  std::string name;
  // oedometer and strain-controlled probes
  double strain_rate = 10; ///< axial natural strain rate [1/s]
  // isotropic
  double pressure = 0;      ///< target [Pa]; 0 with ocr > 0: largest p so far / ocr
  double ocr = 0;           ///< over-consolidation ratio of the target (0: not used)
  double rate = 1e10;       ///< stress ramp rate [Pa/s] (isotropic and stress-controlled probes)
  double tolerance = 0.01;  ///< isotropic hold: |s_a / P - 1| on every axis [-]
  double unbalanced = 0.01; ///< isotropic hold: unbalanced force ratio below [-]
  // probe
  double dp = 1, dq = 0; ///< direction in (p, q) (normalised on use)
  ProbeControl control = ProbeControl::Auto;
  Stop stop;
};

/// Walls of the laboratory box: stiffness, friction and servo (walls.hpp).
struct LabWalls {
  double kn = 4e7;     ///< [N/m]
  double ks = 0;       ///< [N/m]
  double friction = 0; ///< smooth walls by default [-]
  double alpha = 0.5;  ///< servo relaxation factor [-]
  double v_max = 1.0;  ///< servo velocity cap [m/s]
};

/// ParaView snapshots of a laboratory series: `<stem>_<step>.vtp` in `dir` and the index
/// `<stem>.pvd`, rewritten atomically after each snapshot (write_vtp, pvd_text: vtk.hpp). Unlike
/// SnapshotSeries it can start from the entries a checkpoint kept, so that a resumed run extends
/// the index of the interrupted one (lab_snapshots.cpp).
class LabSnapshots {
public:
  /// Creates `dir` if missing (IoError if it cannot).
  LabSnapshots(std::string dir, std::string stem, std::vector<PvdEntry> before = {});
  /// Snapshot of `s` at its current step; the same step twice replaces its entry.
  void add(const System& s);
  [[nodiscard]] const std::vector<PvdEntry>& entries() const { return entries_; }
  [[nodiscard]] std::string pvd_path() const;

private:
  std::string dir_, stem_;
  std::vector<PvdEntry> entries_;
};

/// How the run is stepped and measured.
struct LabControl {
  long measure_every = 50; ///< steps between rows of the record
  LabWalls walls;
  long snapshot_every = 0;  ///< rows between ParaView snapshots (0: none)
  std::string snapshot_dir; ///< folder of the .vtp/.pvd files (the run's `lab.pvd`, a probe's
                            ///< `probe_<name>.pvd`)
};

/// Scalar columns of a laboratory record (glossary names), one value per row.
inline constexpr std::array<const char*, 29> kLabColumns = {"step",
                                                            "time",
                                                            "dt",
                                                            "stage",
                                                            "p",
                                                            "q",
                                                            "sigma_1",
                                                            "sigma_2",
                                                            "sigma_3",
                                                            "sigma_v",
                                                            "sigma_h",
                                                            "k0",
                                                            "eps_1",
                                                            "eps_2",
                                                            "eps_3",
                                                            "eps_v",
                                                            "eps_q",
                                                            "e_macro",
                                                            "e_ball",
                                                            "breakage",
                                                            "bonds_broken",
                                                            "coordination",
                                                            "n_contacts",
                                                            "unbalanced",
                                                            "kinetic_energy",
                                                            "inertial_number",
                                                            "p_lw",
                                                            "q_lw",
                                                            "boundary_work"};

/// Index of column `name` in kLabColumns (compile time; an unknown name does not compile).
consteval std::size_t lab_col(std::string_view name) {
  for (std::size_t c = 0; c < kLabColumns.size(); ++c)
    if (std::string_view(kLabColumns[c]) == name) return c;
  throw "unknown laboratory column";
}

/// A laboratory time series: the scalar columns, the Love-Weber stress (contacts, bonds and
/// wall contacts; Voigt xx yy zz yz xz xy) and the six walls' stresses per row.
struct LabSeries {
  std::array<std::vector<double>, kLabColumns.size()> col;
  std::vector<double> sigma;      ///< rows x 6
  std::vector<double> sigma_wall; ///< rows x 6, BoxWall order
  [[nodiscard]] std::size_t rows() const { return col[0].size(); }
  [[nodiscard]] const std::vector<double>& operator[](const std::string& name) const;
};

/// Outcome of one stage.
struct StageResult {
  std::string name;
  std::string stop_reason; ///< which criterion ended it (axial_strain, breakage, target, ...)
  std::size_t first_row = 0, last_row = 0;
  long steps = 0;
  double wall_seconds = 0;
};

/// The reference of strains and the state counters of a run.
struct LabReference {
  Vec3 length0;                      ///< box edges at the start of the run [m]
  double max_p = 0;                  ///< largest wall p so far [Pa] (for ocr)
  LabSnapshots* snapshots = nullptr; ///< where snapshots go (none: null); not owned
};

/// Where a stage stands: everything its step loop carries from one step to the next besides the
/// System, the series and LabReference. Trivially copyable, so that a checkpoint holds it as
/// bytes and a stage resumed from it continues bitwise (lab_checkpoint.cpp).
struct StageCursor {
  bool begun = false;                            ///< false: the stage starts from the current state
  long k = 0;                                    ///< steps taken in the stage
  double sx0 = 0, sy0 = 0, sz0 = 0;              ///< axis wall stresses at its start [Pa]
  double ez0 = 0, ev0 = 0, eq0 = 0, broken0 = 0; ///< eps_1, eps_v, eps_q, bonds broken there
  std::uint64_t row0 = 0;                        ///< its first row of the series
  Vec3 length0;                   ///< box edges at its start (the strain-driven wall speeds) [m]
  double time0 = 0;               ///< simulated time at its start [s]
  double target_p = 0;            ///< isotropic target P [Pa] (fixed at the start: max_p moves)
  std::array<double, 3> target{}; ///< ramped axis targets of an isotropic stage [Pa]
  double seconds = 0;             ///< wall time spent in the stage (all sessions) [s]
};

/// Calls from inside a stage's step loop (both may be empty).
struct StageHooks {
  /// After every step that did not end the stage, the state complete and consistent (a
  /// checkpoint taken here resumes bitwise). Returning false ends the run there, as a kill
  /// would: run_stage then returns no result.
  std::function<bool(const StageCursor&)> after_step;
  /// At every row: the estimated fraction of the stage done, the largest over its stop
  /// criteria of how far each has come (for the ETA).
  std::function<void(double)> progress;
};

/// Grains on a regular grid inside six walls, not yet touching: a quick, deterministic starting
/// state for tests and demonstrations (a prepared sample comes from `clastic prepare`).
struct GridSampleSpec {
  std::array<int, 3> n{3, 3, 3}; ///< grains per axis
  double spacing = 1.05;         ///< centre spacing / D [-] (> 1: no grain touches another)
  std::uint64_t seed = 1;        ///< grain i gets population_seed(seed, i)
  GrainSpec grain;
  BondStrengthSpec bonds;
  double damping = 0.7;   ///< local damping alpha
  double dt_safety = 0.8; ///< time step / critical
};
[[nodiscard]] Sample grid_sample(const GridSampleSpec& spec, const LabWalls& walls);

/// Set the walls' stiffness, friction, servo constants and areas for the laboratory.
void configure_lab_walls(System& s, const LabWalls& walls);

/// Append one row measured on `s` (wall stresses over the current areas, strains against
/// ref.length0, Love-Weber including the wall contacts; see lab_measure.cpp).
void lab_measure(const Sample& sample, const LabReference& ref, int stage, LabSeries& out);

/// Run one stage on `sample.system`, appending rows to `series`. Throws NumericalError when the
/// stresses stop being finite, InputError-free: the stage was validated when read.
StageResult run_stage(Sample& sample, const Stage& stage, int stage_index, const LabControl& ctl,
                      LabReference& ref, LabSeries& series);

/// The same, resumable: starts the stage unless `cursor.begun`, else continues it from the
/// cursor (restored with the System from a checkpoint). Returns false, `result` unset, when
/// hooks.after_step ended the run; true with `result` when a stop criterion ended the stage.
[[nodiscard]] bool run_stage(Sample& sample, const Stage& stage, int stage_index,
                             const LabControl& ctl, LabReference& ref, LabSeries& series,
                             StageCursor& cursor, const StageHooks& hooks, StageResult& result);

/// One probe of a fan: its stage, its series from its own start and its new break events.
struct ProbeResult {
  StageResult stage;
  LabSeries series;
  std::vector<BreakEvent> breaks;
};

/// Run every probe from a copy of `start` (the branch point), one probe per OpenMP thread
/// (`threads`, 0: the default) and, under mpirun, round-robin over MPI ranks (clastic::mpi);
/// every rank returns every probe's result. Bitwise the same for any thread and rank count:
/// each probe is a function of the copied state only, and results travel as bytes.
std::vector<ProbeResult> run_fan(const Sample& start, const std::vector<Stage>& probes,
                                 const LabControl& ctl, const LabReference& ref, int threads);

struct LabCheckpoints;

/// run_fan with checkpoints (lab_checkpoint.hpp): each probe keeps its own checkpoint beside
/// the run's, written by the thread that runs it; with `resume` (the run's checkpoint that a
/// resumed run read; "" : none), a finished probe is taken from the probe checkpoint beside it
/// and a running one continues from it. `complete` is false when
/// ck.stop_at_step ended a probe (a test's kill): `probes` is then empty.
struct FanOutcome {
  std::vector<ProbeResult> probes;
  bool complete = true;
};
[[nodiscard]] FanOutcome run_fan(const Sample& start, const std::vector<Stage>& probes,
                                 const LabControl& ctl, const LabReference& ref, int threads,
                                 const LabCheckpoints* ck, const std::string& resume,
                                 const Log* log);

/// Serialisation of a probe result for the MPI exchange (lab_fan.cpp).
[[nodiscard]] std::string to_bytes(const ProbeResult& r);
[[nodiscard]] ProbeResult probe_from_bytes(const std::string& bytes);

[[nodiscard]] const char* stage_kind_name(StageKind k);

} // namespace clastic::dem
