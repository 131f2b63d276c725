// Helpers of the FE tests: a run from YAML text, quietly, without files unless asked.
#pragma once

#include "clastic/fem/config.hpp"
#include "clastic/fem/run.hpp"

#include <filesystem>
#include <string>

namespace clastic::fem::test {

FemConfig config_from(const std::string& yaml);
/// Run quietly on `comm`; VTU and record off unless `files`.
FemReport run_yaml(const std::string& yaml, MPI_Comm comm = MPI_COMM_WORLD, bool files = false);
/// The message of the InputError that reading `yaml` throws ("" if none).
std::string input_error(const std::string& yaml);

/// A scratch directory under the system's temporary directory for one run's files (named by
/// the test and the process id, so concurrent test processes do not collide), removed with
/// the object.
class ScratchDir {
public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  /// The record `run.h5` that output() asks for.
  [[nodiscard]] std::string record() const;
  /// A YAML `output:` line: this directory, basename run, no VTU, then `more` (further keys
  /// of the flow map, e.g. "monitor_face: x1").
  [[nodiscard]] std::string output(const std::string& more = "") const;

private:
  std::filesystem::path path_;
};

} // namespace clastic::fem::test
