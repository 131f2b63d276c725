// Checkpoints of a DEM run (docs/dem-scenes.md): one binary file holding the scene text it
// belongs to, the complete System state (System::save_state) and the run's own state (time
// series and snapshot index so far). Written atomically (core/files.hpp): a run killed while
// writing leaves the previous checkpoint intact. Resuming gives the bitwise-identical final
// state and record of an uninterrupted run (tests/dem/test_checkpoint.cpp).
#pragma once

#include "clastic/dem/io/run.hpp"

#include <string>

namespace clastic::dem {

void write_checkpoint(const std::string& path, const Scene& sc, const RunState& state);

/// Restore `sc.system` and `state` from `path`; `sc` must come from the same scene text
/// (InputError otherwise). Throws IoError for a missing, truncated or foreign file.
void read_checkpoint(const std::string& path, Scene& sc, RunState& state);

} // namespace clastic::dem
