// `clastic calibrate FILE.yaml [-o record.h5] [--emit-material FILE]`: fit a registered material
// model to DEM laboratory (or element-test) records with NLopt (docs/calibration.md).
#include "commands.hpp"

#include "clastic/calibration/io.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/files.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/core/record.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <optional>

namespace clastic::app {

void add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "calibrate",
      "Fit a material model (mcc, breakage_cam_clay, ...) to DEM laboratory records with NLopt: "
      "parameters with 95 % intervals, correlations and what the data cannot pin");
  static std::string file, output, emit;
  static std::vector<std::string> runs;
  static int threads = 0;
  static bool quiet = false;
  cmd->add_option("file", file, "YAML input (docs/calibration.md)")->required();
  cmd->add_option("-o,--output", output, "HDF5 record (default: <input stem>.h5)");
  cmd->add_option("--emit-material", emit,
                  "also write the fitted material as a YAML block for element-test and fem");
  cmd->add_option("--run", runs,
                  "NAME=RECORD: the record of a laboratory run named in data: - {run: NAME} "
                  "(what `clastic study` passes; repeatable)");
  cmd->add_option("-t,--threads", threads, "threads for the starts (default: the input's)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("-q,--quiet", quiet, "no summary");
  cmd->callback([] {
    using namespace calibration;
    // Under mpirun the starts are shared round-robin by the ranks (calibrate()); every rank
    // ends with the same fit, and rank 0 alone writes the record and the material, and reports.
    const mpi::Session session;
    const bool root = mpi::rank() == 0;
    const Log log(quiet || !root ? Verbosity::Quiet : Verbosity::Normal);
    const auto input = InputFile::load(file);
    RunRecords run_records;
    for (const auto& r : runs) {
      const auto eq = r.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == r.size())
        throw InputError(SourceLocation{"--run", 0, 0}, "--run", r, "not NAME=RECORD",
                         "NAME=RECORD, e.g. isotropic=lab.h5");
      run_records[r.substr(0, eq)] = r.substr(eq + 1);
    }
    CalibrationInput in = read_calibration(*input, run_records);
    if (threads > 0) in.setup.optimiser.threads = threads;
    if (output.empty()) output = std::filesystem::path(file).stem().string() + ".h5";
    lock_output(output, "record (-o)");
    std::size_t rows = 0;
    for (const auto& p : in.setup.paths)
      rows += p.rows.size() - 1;
    log.info(fmt::format("calibrate: model {}, {} free parameter(s), {} path(s), {} rows; {} "
                         "starts on {} thread(s) x {} MPI rank(s){}",
                         in.setup.model, in.setup.free.size(), in.setup.paths.size(), rows,
                         in.setup.optimiser.starts, in.setup.optimiser.threads, mpi::size(),
                         in.setup.optimiser.global_check ? ", CRS2 cross-check" : ""));
    for (const auto& [name, v] : in.staged.values)
      log.info(
          fmt::format("  staged estimate {:<8} {:.6g}  ({})", name, v, in.staged.notes.at(name)));
    // The breakage contours first (their input errors before the long fit).
    std::optional<ContourComparison> contours;
    if (!in.contour_levels.empty()) {
      std::vector<Path> probes;
      for (const auto& p : in.setup.paths)
        if (p.control == Control::ProbeStress || p.control == Control::ProbeStrain)
          probes.push_back(p);
      contours = fit_contours(probes, in.contour_levels, in.contour_basis);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const FitResult r = calibrate(in.setup, &log);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!root) return;

    RecordWriter w(output, "calibration");
    w.provenance(input.get(), command_line());
    write_calibration_record(w, in, r);
    if (contours) {
      const ContourComparison& c = *contours;
      write_contours(w, in, r, c);
      const auto model = model_yield_at_levels(in, r, c);
      log.info(fmt::format("  breakage contours ({} basis): shared M {:.4g} [{:.4g}, {:.4g}]; "
                           "AICc prefers {}",
                           basis_name(c.basis), c.shared.M.value, c.shared.M.lower,
                           c.shared.M.upper,
                           c.shared_preferred ? "one shared M" : "one M per level"));
      for (std::size_t i = 0; i < c.levels.size(); ++i)
        log.info(
            fmt::format("    level {:.4g}: {} points, pc {:.4g} [{:.4g}, {:.4g}] (own M "
                        "{:.3g}); algebraic M {:.3g}, pc {:.4g}; model M_yield {:.3g}, pc {:.4g}",
                        c.levels[i], c.points[i].size(), c.shared.pc[i].value, c.shared.pc[i].lower,
                        c.shared.pc[i].upper, c.separate[i].M.value, c.algebraic[i].M,
                        c.algebraic[i].pc, model[i].first, model[i].second));
    }
    w.attribute("/", "run_seconds", secs);
    w.attribute("/", "mpi_ranks", std::int64_t(mpi::size()));
    w.commit();
    if (!emit.empty()) write_text_atomic(emit, fitted_material_yaml(in, r));

    log.info(fmt::format("  objective {:.6g} ({} residuals, residual variance {:.4g}), {} "
                         "evaluations in {:.3g} s; {} of {} starts at the optimum; condition "
                         "number {:.3g}",
                         r.objective, r.n_residuals, r.residual_variance, r.evaluations, secs,
                         r.starts_at_optimum, r.starts.size(), r.condition_number));
    for (std::size_t i = 0; i < r.names.size(); ++i)
      log.info(fmt::format("  {:<10} {:.6g}  95 % [{:.6g}, {:.6g}]", r.names[i], r.estimate[i],
                           r.lower[i], r.upper[i]));
    for (const auto& p : r.paths) {
      std::string q;
      for (const auto& [name, v] : p.rms)
        q += fmt::format(" {} {:.3g}", name, v);
      log.info(fmt::format("  path {:<10} {:>5} rows, rms (in scales):{}{}", p.name, p.rows, q,
                           p.replay.reached < 1
                               ? fmt::format(" (replay reached {:.0f} %: {})",
                                             100 * p.replay.reached, p.replay.message)
                               : ""));
    }
    for (const auto& wmsg : r.warnings)
      log.warn(wmsg);
    log.info("record: " + output + (emit.empty() ? "" : ", material: " + emit));
  });
}

} // namespace clastic::app
