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

/// The declaration of `name` in `table` (logic_error when it has none).
const ParamSpec& declared(const ParamTable& table, const std::string& name);
/// A command-line value overriding a declared parameter, checked as the input file's value
/// would be (finite, integer where declared so, within the bounds): InputError naming the
/// option, the value and what is allowed, `overrides` (e.g. "crush.n_grains") among it.
double checked_option(const std::string& option, const std::string& raw, const ParamSpec& spec,
                      const std::string& overrides);
/// CLI11 check of a real option: a finite number in [lo, hi] (CLI::Range lets NaN through).
CLI::Validator finite_in(double lo, double hi);
/// An OpenMP thread count given on the command line: an integer in [0, 4096].
int checked_threads(const std::string& option, const std::string& raw);
/// Before a run: IoError naming the path and the OS's reason unless a file can be written at
/// `path` or in folder `dir` (a missing folder: unless it can be created). Nothing is created;
/// empty paths are not checked.
void check_writable_file(const std::string& path, const std::string& what);
void check_writable_folder(const std::string& dir, const std::string& what);
/// Hold an exclusive lock on the output `path` for the rest of the process: flock on the hidden
/// file `.NAME.lock` beside it (released by the OS when the process ends, kill -9 included;
/// removed at a normal exit). A second clastic run given the same output stops at once with an
/// IoError naming it, instead of clobbering the first run's checkpoints and record. Only MPI rank
/// 0 locks (it alone writes the record); an empty path is not locked.
void lock_output(const std::string& path, const std::string& what);

/// Every declared parameter table, in documentation order (for `clastic params`).
std::vector<const ParamTable*> all_param_tables();

// One line per subcommand; each is defined in its own cmd_*.cpp.
void add_params_command(CLI::App& app);
void add_element_test_command(CLI::App& app);
void add_crush_command(CLI::App& app);     // cmd_crush.cpp
void add_dem_command(CLI::App& app);       // cmd_dem.cpp: `clastic dem run`, `dem pack`
void add_lab_command(CLI::App& app);       // cmd_lab.cpp: `clastic lab FILE`
void add_prepare_command(CLI::App& app);   // cmd_prepare.cpp: `clastic prepare`
void add_bench_command(CLI::App& app);     // `clastic bench <what>`, see cmd_bench.cpp
void add_fem_command(CLI::App& app);       // cmd_fem.cpp, only with CLASTIC_HAVE_FEM
void add_calibrate_command(CLI::App& app); // cmd_calibrate.cpp, only with CLASTIC_HAVE_CALIBRATION
void add_study_command(CLI::App& app);     // cmd_study.cpp, only with CLASTIC_HAVE_STUDY

/// The granular20k initial state of `bench dem` and `bench dem-effects`: `given` (--input: a
/// ball record or CSV) or the ball record in the source tree (examples/bench/README.md);
/// InputError naming --input when there is none (bench_dem.cpp).
std::string granular20k_input(const std::string& given);

// `clastic bench` children, each defined in its own bench_*.cpp.
void add_bench_constitutive(CLI::App& bench);
void add_bench_dem(CLI::App& bench);
void add_bench_dem_bonded(CLI::App& bench);  // bench_dem_bonded.cpp
void add_bench_dem_effects(CLI::App& bench); // bench_dem_effects.cpp
void add_bench_crush(CLI::App& bench);       // bench_crush.cpp
void add_bench_fem(CLI::App& bench);         // bench_fem.cpp, only with CLASTIC_HAVE_FEM
void add_bench_calibrate(
    CLI::App& bench); // bench_calibrate.cpp, only with CLASTIC_HAVE_CALIBRATION

} // namespace clastic::app
