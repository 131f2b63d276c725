// `clastic crush FILE`: single-grain platen tests of a population of grains, with Weibull
// statistics of their strengths (docs/grains.md).
#include "commands.hpp"

#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/crush.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

namespace clastic::app {

void add_crush_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "crush", "Crush grains one by one between rigid platens and fit Weibull statistics to "
               "their strengths; writes an HDF5 record");
  static std::string file, output;
  static long grains = 0;
  static int threads = -1;
  static double speed = 0;
  static bool quiet = false;
  cmd->add_option("file", file, "YAML input with sections grain, bond_strength, crush")->required();
  cmd->add_option("-o,--output", output, "HDF5 record (default: <input stem>.h5)");
  cmd->add_option("-n,--grains", grains, "override crush.n_grains");
  cmd->add_option("-t,--threads", threads, "override crush.threads");
  cmd->add_option("--platen-speed", speed, "override crush.platen_speed [m/s]")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", quiet, "no summary");
  cmd->callback([] {
    // Under mpirun the grains are shared round-robin by the ranks (crush_population); every
    // rank ends with the whole population, and rank 0 alone writes the record and reports.
    const mpi::Session session;
    const bool root = mpi::rank() == 0;
    const Log log(quiet || !root ? Verbosity::Quiet : Verbosity::Normal);
    const auto input = InputFile::load(file);
    dem::CrushSetup setup = dem::read_crush_setup(*input);
    if (grains > 0) setup.n_grains = static_cast<std::size_t>(grains);
    if (threads >= 0) setup.threads = threads;
    if (speed > 0) setup.platen.speed = speed;
    if (output.empty()) output = std::filesystem::path(file).stem().string() + ".h5";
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
    w.attribute("/", "mpi_ranks", double(mpi::size()));
    // The values used, command-line overrides included (/parameters holds the file's).
    w.attribute("/", "platen_speed", setup.platen.speed);
    w.attribute("/", "n_grains", double(setup.n_grains));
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
