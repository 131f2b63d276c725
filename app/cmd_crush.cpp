// `clastic crush FILE`: single-grain platen tests of a population of grains, with Weibull
// statistics of their strengths (docs/grains.md).
#include "commands.hpp"

#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/crush/crush.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

namespace clastic::app {

void add_crush_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "crush", "Crush grains one by one between rigid platens and fit Weibull statistics to "
               "their strengths; writes an HDF5 record");
  static std::string file, output;
  // Overrides are read as text and checked against their declarations (cli_checks.cpp).
  static std::string grains, threads, speed;
  static CLI::Option *grains_opt = nullptr, *threads_opt = nullptr, *speed_opt = nullptr;
  static bool quiet = false;
  cmd->add_option("file", file, "YAML input with sections grain, bond_strength, crush")->required();
  cmd->add_option("-o,--output", output, "HDF5 record (default: <input stem>.h5)");
  grains_opt = cmd->add_option("-n,--grains", grains, "override crush.n_grains");
  threads_opt = cmd->add_option("-t,--threads", threads, "override crush.threads");
  speed_opt = cmd->add_option("--platen-speed", speed, "override crush.platen_speed [m/s]");
  cmd->add_flag("-q,--quiet", quiet, "no summary");
  cmd->callback([] {
    // Under mpirun the grains are shared round-robin by the ranks (crush_population); every
    // rank ends with the whole population, and rank 0 alone writes the record and reports.
    const mpi::Session session;
    const bool root = mpi::rank() == 0;
    const Log log(quiet || !root ? Verbosity::Quiet : Verbosity::Normal);
    const auto input = InputFile::load(file);
    dem::CrushSetup setup = dem::read_crush_setup(*input);
    const ParamTable& table = dem::crush_param_table();
    if (grains_opt->count())
      setup.n_grains = static_cast<std::size_t>(
          checked_option("--grains", grains, declared(table, "n_grains"), "crush.n_grains"));
    if (threads_opt->count())
      setup.threads =
          int(checked_option("--threads", threads, declared(table, "threads"), "crush.threads"));
    if (speed_opt->count())
      setup.platen.speed = checked_option("--platen-speed", speed, declared(table, "platen_speed"),
                                          "crush.platen_speed");
    if (output.empty()) output = std::filesystem::path(file).stem().string() + ".h5";
    if (root) check_writable_file(output, "record (-o)");
    lock_output(output, "record (-o)");
    log.info(fmt::format("crush: {} grains ({} lattice, cutoff {} d), platen speed {} m/s, "
                         "{} MPI rank(s)",
                         setup.n_grains, dem::lattice_name(setup.grain.lattice),
                         setup.grain.cutoff_ratio, setup.platen.speed, mpi::size()));
    const auto t0 = std::chrono::steady_clock::now();
    const dem::CrushPopulation c = dem::crush_population(setup);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!root) return;
    RecordWriter w(output, "crush");
    w.provenance(input.get(), command_line());
    write_crush_record(w, setup, c);
    w.attribute("/", "run_seconds", secs);
    w.attribute("/", "mpi_ranks", std::int64_t(mpi::size()));
    // The values used, command-line overrides included (/parameters holds the file's).
    w.attribute("/", "platen_speed", setup.platen.speed);
    w.attribute("/", "n_grains", std::int64_t(setup.n_grains));
    w.commit();
    const auto& p = c.population;
    log.info(fmt::format("  {} of {} grains failed; {:.3g} s ({:.3g} s per grain)", p.n_failed,
                         setup.n_grains, secs, secs / double(setup.n_grains)));
    if (p.rank.n == 0) {
      log.warn("fewer than 3 grains failed: no Weibull fit");
      log.info("record: " + output);
      return;
    }
    log.info(fmt::format("  rank: m = {:.3f}, sigma0 = {:.4g} MPa, R^2 = {:.3f}", p.rank.m,
                         p.rank.sigma0 * 1e-6, p.rank.r_squared));
    log.info(fmt::format("  ML:   m = {:.3f} [{:.3f}, {:.3f}], sigma0 = {:.4g} [{:.4g}, {:.4g}] "
                         "MPa ({:.0f} %)",
                         p.mle.m, p.mle.m_lo, p.mle.m_hi, p.mle.sigma0 * 1e-6,
                         p.mle.sigma0_lo * 1e-6, p.mle.sigma0_hi * 1e-6, 100 * p.mle.confidence));
    log.info("record: " + output);
  });
}

} // namespace clastic::app
