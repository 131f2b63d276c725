// The subcommands of `clastic`. Each module's command lives in its own cmd_*.cpp and is added
// here; main.cpp only parses, dispatches and turns errors into messages and exit codes.
#pragma once

#include "clastic/core/params.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace clastic::app {

/// Exit code set by the command that ran (0 unless it says otherwise).
int& exit_code();
/// The command line as typed, for record provenance.
const std::string& command_line();

/// Every declared parameter table, in documentation order (for `clastic params`).
std::vector<const ParamTable*> all_param_tables();

// One line per subcommand; each is defined in its own cmd_*.cpp.
void add_params_command(CLI::App& app);
void add_element_test_command(CLI::App& app);
void add_crush_command(CLI::App& app); // cmd_crush.cpp
void add_dem_command(CLI::App& app);   // cmd_dem.cpp: `clastic dem run`
void add_lab_command(CLI::App& app);   // cmd_lab.cpp: `clastic lab FILE`
void add_prepare_command(CLI::App& app); // cmd_prepare.cpp: `clastic prepare`
void add_bench_command(CLI::App& app); // `clastic bench <what>`, see cmd_bench.cpp
void add_fem_command(CLI::App& app);   // cmd_fem.cpp, only with CLASTIC_HAVE_FEM
void add_calibrate_command(CLI::App& app); // cmd_calibrate.cpp, only with CLASTIC_HAVE_CALIBRATION

// `clastic bench` children, each defined in its own bench_*.cpp.
void add_bench_constitutive(CLI::App& bench);
void add_bench_dem(CLI::App& bench);
void add_bench_dem_bonded(CLI::App& bench); // bench_dem_bonded.cpp
void add_bench_dem_effects(CLI::App& bench); // bench_dem_effects.cpp
void add_bench_crush(CLI::App& bench);      // bench_crush.cpp
void add_bench_fem(CLI::App& bench); // bench_fem.cpp, only with CLASTIC_HAVE_FEM
void add_bench_calibrate(CLI::App& bench); // bench_calibrate.cpp, only with CLASTIC_HAVE_CALIBRATION

} // namespace clastic::app
