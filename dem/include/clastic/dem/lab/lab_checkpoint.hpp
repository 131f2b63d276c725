// Checkpoints of `clastic lab` and --resume (docs/lab-tests.md "Checkpoints and --resume").
//
// The run's checkpoint (one binary file, written atomically: core files.hpp, temp + rename)
// holds the input text it belongs to, the identity of the sample, the complete System state
// (System::save_state, checkpoint_state.cpp: the machinery of `clastic dem run`), the stage in
// progress with its loop state (StageCursor), the series, the finished stages and the snapshot
// index so far. From the fan's branch point on it holds that state (stage = the number of
// stages), and each probe keeps its own checkpoint beside it, `<checkpoint>.probe_<name>`,
// written only by the thread (and rank) that runs the probe: its state while it runs, its result
// once it is finished. A resumed run rebuilds the sample from the input, restores the System
// over it and continues; every value is copied as bytes, so the record is bitwise that of an
// uninterrupted run (tests/app/lab_resume.cmake).
#pragma once

#include "clastic/dem/lab/lab_input.hpp"

#include <string>
#include <vector>

namespace clastic::dem {

struct LabCheckpoints {
  std::string path;       ///< the run's checkpoint ("" : none)
  long every = 0;         ///< written at System steps that are multiples of this (0: off)
  double minutes = 0;     ///< and after this many wall minutes since the last one (0: off)
  long stop_at_step = -1; ///< testing: end the run after this step as if killed (-1: never)
  std::string input_name; ///< the input file (for messages)
  std::string input_text; ///< the input the run belongs to: a checkpoint of another is refused
  [[nodiscard]] bool writes() const { return !path.empty() && (every > 0 || minutes > 0); }
};

/// A laboratory run besides its System, as a checkpoint keeps it.
struct LabProgress {
  std::size_t stage = 0;           ///< the stage in progress (== number of stages: the fan)
  StageCursor cursor;              ///< the loop state of that stage
  Vec3 length0;                    ///< LabReference::length0
  double max_p = 0;                ///< LabReference::max_p
  LabSeries series;                ///< every row so far
  std::vector<StageResult> stages; ///< the finished stages
  std::vector<PvdEntry> snapshots; ///< the index lab.pvd so far
};

/// A probe of a fan as its checkpoint keeps it: finished (its result) or running.
struct ProbeProgress {
  long branch_step = 0; ///< System step of the fan's branch point
  bool finished = false;
  ProbeResult result; ///< when finished
  // while running (with the probe's System):
  StageCursor cursor;
  Vec3 length0;
  double max_p = 0;
  LabSeries series;
  std::vector<PvdEntry> snapshots;
};

[[nodiscard]] std::string probe_checkpoint_path(const std::string& run_checkpoint,
                                                const std::string& probe);

/// Write the run's checkpoint to ck.path atomically (IoError if it cannot).
void write_lab_checkpoint(const LabCheckpoints& ck, const Sample& sample, const LabProgress& p);

/// Restore sample.system and `p` from `path`. `sample` is the one the input builds (its System
/// state is replaced). InputError when the checkpoint was written for another input (naming the
/// first line that differs) or another sample; IoError for a missing, truncated or foreign file.
void read_lab_checkpoint(const std::string& path, const LabCheckpoints& ck, Sample& sample,
                         LabProgress& p);

/// A probe's checkpoint; `sample` is the probe's own copy (its System is saved while running).
void write_probe_checkpoint(const std::string& path, const LabCheckpoints& ck,
                            const std::string& probe, const Sample& sample, const ProbeProgress& p);

/// Read a probe's checkpoint into `p` (and, while running, its System into `sample`, a copy of
/// the branch point at step `branch_step`). Returns false when there is no such file; errors as
/// read_lab_checkpoint, and InputError when it belongs to another probe or branch point.
bool read_probe_checkpoint(const std::string& path, const LabCheckpoints& ck,
                           const std::string& probe, long branch_step, Sample& sample,
                           ProbeProgress& p);

} // namespace clastic::dem
