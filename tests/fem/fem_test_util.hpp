// Helpers of the FE tests: a run from YAML text, quietly, without files unless asked.
#pragma once

#include "clastic/fem/config.hpp"
#include "clastic/fem/run.hpp"

#include <string>

namespace clastic::fem::test {

FemConfig config_from(const std::string& yaml);
/// Run quietly on `comm`; VTU and record off unless `files`.
FemReport run_yaml(const std::string& yaml, MPI_Comm comm = MPI_COMM_WORLD, bool files = false);
/// The message of the InputError that reading `yaml` throws ("" if none).
std::string input_error(const std::string& yaml);

} // namespace clastic::fem::test
