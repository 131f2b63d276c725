// `clastic dem run SCENE [-o rec.h5] [--resume CHECKPOINT] [--threads N]`: run a DEM scene
// (docs/dem-scenes.md) and write its HDF5 record; checkpoints let a killed run continue to the
// bitwise-identical result. `clastic dem pack BALLS -o STATE.h5`: a ball file as a ball record.
#include "commands.hpp"

#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/io/ball_csv.hpp"
#include "clastic/dem/io/checkpoint.hpp"
#include "clastic/dem/io/run.hpp"
#include "clastic/dem/io/scene.hpp"

#include <fmt/format.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <chrono>
#include <filesystem>

namespace clastic::app {

void add_dem_command(CLI::App& app) {
  auto* dem = app.add_subcommand("dem", "DEM simulations");
  dem->require_subcommand(1);
  auto* cmd = dem->add_subcommand("run", "Run a DEM scene (YAML) and write its HDF5 record");
  static std::string scene_file, output, resume, checkpoint, snapshots, threads_text;
  static bool quiet = false;
  cmd->add_option("scene", scene_file, "YAML scene (docs/dem-scenes.md)")->required();
  cmd->add_option("-o,--output", output, "HDF5 record (default: <scene stem>.h5)");
  cmd->add_option("--resume", resume, "continue from this checkpoint of the same scene");
  cmd->add_option("--checkpoint", checkpoint,
                  "checkpoint file written on run.checkpoint_every / checkpoint_minutes "
                  "(default: <record>.ckpt)");
  cmd->add_option(
      "--snapshots", snapshots,
      "folder of ParaView snapshots on run.snapshot_every (default: <record stem>_vtk)");
  cmd->add_option("-t,--threads", threads_text, "OpenMP threads (0: the default)");
  cmd->add_flag("-q,--quiet", quiet, "no progress or summary");
  cmd->callback([] {
    const Log log(quiet ? Verbosity::Quiet : Verbosity::Normal);
    const int threads = threads_text.empty() ? 0 : checked_threads("--threads", threads_text);
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
#endif
    const auto input = InputFile::load(scene_file);
    dem::Scene sc = dem::read_scene(*input);
    if (output.empty()) output = std::filesystem::path(scene_file).stem().string() + ".h5";
    check_writable_file(output, "record (-o)");
    lock_output(output, "record (-o)");
    const std::string stem = std::filesystem::path(output).stem().string();
    dem::RunOutput out;
    out.stem = stem;
    out.checkpoint = checkpoint.empty() ? output + ".ckpt" : checkpoint;
    if (sc.run.checkpoint_every == 0 && sc.run.checkpoint_minutes == 0) out.checkpoint.clear();
    out.snapshot_dir =
        snapshots.empty() ? (std::filesystem::path(output).parent_path() / (stem + "_vtk")).string()
                          : snapshots;
    if (!out.checkpoint.empty()) check_writable_file(out.checkpoint, "checkpoint (--checkpoint)");
    if (sc.run.snapshot_every > 0) check_writable_folder(out.snapshot_dir, "snapshot folder");
    dem::RunState state;
    if (!resume.empty()) {
      dem::read_checkpoint(resume, sc, state);
      log.info(fmt::format("dem run: resumed {} at step {} (t = {:.6g} s)", resume,
                           sc.system.step_count(), sc.system.time()));
    } else {
      dem::init_scene(sc);
    }
    const auto& s = sc.system;
    log.info(fmt::format("dem run: {} balls, {} bonds, {} walls, dt = {:.4g} s, {} steps{}",
                         s.balls.size(), s.bonds.size(), s.walls.size(), s.dt(), sc.run.n_steps,
                         s.box.any_periodic() ? ", periodic cell" : ""));
    const long start = s.step_count();
    const auto t0 = std::chrono::steady_clock::now();
    dem::run_scene(sc, state, out, log);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    RecordWriter w(output, "dem_run");
    w.provenance(input.get(), command_line());
    dem::write_run_record(w, sc, state);
    w.attribute("/", "run_seconds", secs);
    if (!resume.empty()) w.attribute("/", "resumed_from", resume);
    w.commit();
    const auto& r = state.series;
    const std::size_t last = r.rows() - 1;
    log.info(fmt::format(
        "  {:.3g} s, {:.3g} ball-steps/s; final p = {:.4g} Pa, {} contacts, "
        "{} bonds broken, {} rebuilds",
        secs, double(s.balls.size()) * double(sc.run.n_steps - start) / std::max(secs, 1e-9),
        r.col[3][last], r.col[5][last], s.break_events().size(), s.n_rebuilds()));
    for (std::size_t k = 0; k < r.n_walls; ++k)
      log.info(
          fmt::format("  wall {}: stress {:.4g} Pa, Love-Weber {:.4g} Pa, difference {:+.2f} %", k,
                      r.sigma_wall[last * r.n_walls + k], r.sigma_wall_lw[last * r.n_walls + k],
                      100 * r.sigma_wall_difference[last * r.n_walls + k]));
    log.info("record: " + output);
  });

  // `clastic dem pack BALLS.csv -o STATE.h5`: the same state as a ball record (bitwise).
  auto* pack = dem->add_subcommand(
      "pack", "Write a ball file (CSV) as a ball record: every number kept bitwise, smaller "
              "(docs/dem-scenes.md, \"Ball files\")");
  static std::string pack_in, pack_out;
  pack->add_option("balls", pack_in, "ball file (CSV or ball record)")->required();
  pack->add_option("-o,--output", pack_out, "ball record to write")->required();
  pack->callback([] {
    check_writable_file(pack_out, "ball record (-o)");
    const dem::BallFile state = dem::read_ball_file(pack_in);
    dem::write_ball_record(pack_out, state, std::filesystem::path(pack_in).filename().string());
    fmt::print("{}: {} balls, read back bitwise\n", pack_out, state.balls.size());
  });
}

} // namespace clastic::app
