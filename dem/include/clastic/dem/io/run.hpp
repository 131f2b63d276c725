// The run loop of `clastic dem run` (docs/dem-scenes.md): steps the System, takes the measures
// every N steps into a time series, writes ParaView snapshots and checkpoints on their cadence,
// reports progress with ETA, and writes the HDF5 record at the end.
#pragma once

#include "clastic/core/log.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/io/scene.hpp"
#include "clastic/dem/io/vtk.hpp"

#include <array>
#include <string>
#include <vector>

namespace clastic::dem {

/// Scalar columns of the time series, glossary names (one value per measured step).
inline constexpr std::array<const char*, 19> kSeriesNames = {"step",
                                                             "time",
                                                             "dt",
                                                             "p",
                                                             "q",
                                                             "n_contacts",
                                                             "coordination",
                                                             "porosity",
                                                             "unbalanced",
                                                             "kinetic_energy",
                                                             "strain_energy",
                                                             "boundary_work",
                                                             "friction_dissipation",
                                                             "damping_dissipation",
                                                             "viscous_dissipation",
                                                             "body_work",
                                                             "bonds_intact",
                                                             "bonds_broken",
                                                             "n_rebuilds"};

/// The time series so far: scalar columns, the Love-Weber stress over contacts and bonds
/// (6 per row, Voigt xx yy zz yz xz xy, compression positive; over the volume between the
/// walls in a walled scene) and each wall's normal stress beside the Love-Weber one.
struct RunSeries {
  std::array<std::vector<double>, kSeriesNames.size()> col;
  std::vector<double> sigma;
  std::vector<double> sigma_wall;
  /// Per wall: the Love-Weber normal stress along its normal (contacts, bonds and wall
  /// contacts, over the volume between the walls) times the face area over the wall's `area`
  /// (so that it compares with sigma_wall = F_n / area), and (sigma_wall - that) / |that|.
  std::vector<double> sigma_wall_lw, sigma_wall_difference;
  std::size_t n_walls = 0;
  [[nodiscard]] std::size_t rows() const { return col[0].size(); }
};

/// Append one row measured on the current state of `s`.
void measure_row(const System& s, RunSeries& out);

/// Everything a run carries besides the System: restored from a checkpoint on --resume.
struct RunState {
  RunSeries series;
  std::vector<PvdEntry> snapshots; ///< the .pvd index so far
};

struct RunOutput {
  std::string checkpoint;   ///< checkpoint path ("" : none written)
  std::string snapshot_dir; ///< folder of the .vtp files and the .pvd ("" : none)
  std::string stem = "dem";
  long stop_at_step = -1; ///< tests: return after this step as if killed (no record)
};

/// Run `sc.system` (initialised or restored) to sc.run.n_steps. Returns false when stopped at
/// out.stop_at_step, true when the run finished.
bool run_scene(Scene& sc, RunState& state, const RunOutput& out, const Log& log);

/// The record of a finished run: provenance, parameters, /series, /breaks, /final.
void write_run_record(RecordWriter& w, const Scene& sc, const RunState& state);
/// Break events as datasets of `group`: step, time, ball_id (n x 2), grain_id, mode, position
/// (n x 3), normal_force, shear_force; the one /breaks layout of run, laboratory and crush
/// records (docs/records.md).
void write_break_events(RecordWriter& w, const std::string& group,
                        const std::vector<BreakEvent>& ev);

} // namespace clastic::dem
