// `clastic lab FILE`: laboratory protocols on a soil sample in a box of six walls: 1D
// compression, isotropic loading and unloading, stress-path probes and fans of probes from one
// state (docs/lab-tests.md). Under mpirun the probes of a fan are shared among the ranks; rank 0
// writes the record. Checkpoints on lab.checkpoint_every / checkpoint_minutes; --resume continues
// from one (lab_checkpoint.hpp).
#include "commands.hpp"

#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/lab/lab_checkpoint.hpp"
#include "clastic/dem/lab/lab_input.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

namespace clastic::app {

void add_lab_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "lab", "Laboratory tests on a DEM soil sample (1D, isotropic, stress-path probes, probe "
             "fans); writes an HDF5 record");
  static std::string file, output, snapshots, save_sample, resume, checkpoint, threads;
  static CLI::Option* threads_opt = nullptr;
  static long stop_at_step = -1;
  static double checkpoint_minutes = -1;
  static long checkpoint_every = -1;
  static bool quiet = false;
  cmd->add_option("file", file,
                  "YAML input with sections sample, grain, bond_strength, lab, stages")
      ->required();
  cmd->add_option("-o,--output", output, "HDF5 record (default: <input stem>.h5)");
  threads_opt =
      cmd->add_option("-t,--threads", threads, "override lab.threads (OpenMP threads of a fan)");
  cmd->add_option("-s,--snapshots", snapshots,
                  "folder of ParaView snapshots every lab.snapshot_every rows (default: "
                  "<output stem>_vtk when snapshot_every > 0)");
  cmd->add_option("--save-sample", save_sample,
                  "write the state at the end of the stages (the fan's branch point) as a sample "
                  "file for later runs (sample.file)");
  cmd->add_option("--resume", resume,
                  "continue from this checkpoint of the same input (the record is bitwise that "
                  "of an uninterrupted run)");
  cmd->add_option("--checkpoint", checkpoint,
                  "checkpoint file written on lab.checkpoint_every / checkpoint_minutes "
                  "(default: <record>.ckpt; the probes of a fan beside it, <file>.probe_<name>)");
  cmd->add_option("--checkpoint-minutes", checkpoint_minutes,
                  "override lab.checkpoint_minutes (what `clastic study` sets; checkpoints never "
                  "change the record)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--checkpoint-every", checkpoint_every,
                  "override lab.checkpoint_every (time steps; 0: none)")
      ->check(CLI::Range(0L, 1000000000000L));
  cmd->add_option("--stop-at-step", stop_at_step,
                  "testing: end after this time step as if killed (no record; the checkpoints "
                  "written so far stay)");
  cmd->add_flag("-q,--quiet", quiet, "no progress lines");
  cmd->callback([] {
    const mpi::Session session;
    const bool root = mpi::rank() == 0;
    const Log log(quiet || !root ? Verbosity::Quiet : Verbosity::Normal);
    const auto input = InputFile::load(file);
    dem::LabSetup setup = dem::read_lab_setup(*input);
    if (threads_opt->count()) {
      const ParamTable* lab = nullptr;
      for (const auto* t : dem::lab_param_tables())
        if (t->section() == "lab") lab = t;
      if (!lab) throw std::logic_error("no 'lab' table among lab_param_tables()");
      setup.threads =
          int(checked_option("--threads", threads, declared(*lab, "threads"), "lab.threads"));
    }
    if (checkpoint_minutes >= 0) setup.checkpoint_minutes = checkpoint_minutes;
    if (checkpoint_every >= 0) setup.checkpoint_every = checkpoint_every;
    if (output.empty()) output = std::filesystem::path(file).stem().string() + ".h5";
    if (setup.control.snapshot_every > 0)
      setup.control.snapshot_dir =
          snapshots.empty() ? std::filesystem::path(output).replace_extension().string() + "_vtk"
                            : snapshots;
    // Every output is checked writable before the run, not found unwritable after it.
    if (root) {
      check_writable_file(output, "record (-o)");
      lock_output(output, "record (-o)");
      check_writable_file(save_sample, "sample file (--save-sample)");
      check_writable_folder(setup.control.snapshot_dir, "snapshot folder");
      if (setup.checkpoint_every > 0 || setup.checkpoint_minutes > 0)
        check_writable_file(checkpoint.empty() ? output + ".ckpt" : checkpoint,
                            "checkpoint (--checkpoint)");
    }
    const auto t0 = std::chrono::steady_clock::now();
    dem::Sample sample = dem::lab_sample(setup);
    log.info(fmt::format("lab: {} grains, {} balls, {} bonds ({}), e = {:.4f}; {} stages{}",
                         sample.n_grains, sample.system.balls.size(), sample.system.bonds.size(),
                         setup.sample_file.empty() ? "grid sample" : setup.sample_file,
                         dem::macro_void_ratio(sample), setup.stages.size(),
                         setup.fan.empty() ? std::string()
                                           : fmt::format(", then a fan of {} probes on {} rank(s)",
                                                         setup.fan.size(), mpi::size())));
    dem::LabCheckpoints ck;
    ck.path = checkpoint.empty() ? output + ".ckpt" : checkpoint;
    ck.every = setup.checkpoint_every;
    ck.minutes = setup.checkpoint_minutes;
    ck.stop_at_step = stop_at_step;
    ck.input_name = input->name();
    ck.input_text = input->text();
    if (ck.writes() && root)
      log.info(fmt::format("  checkpoints: {}{}{}", ck.path,
                           ck.every > 0 ? fmt::format(", every {} steps", ck.every) : "",
                           ck.minutes > 0 ? fmt::format(", every {} min", ck.minutes) : ""));
    const dem::LabRun run = dem::run_lab(setup, sample, &log, &ck, resume);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!run.complete) {
      log.info(fmt::format("lab: stopped after step {} (--stop-at-step), no record written; "
                           "continue with --resume {}",
                           stop_at_step, ck.path));
      return;
    }
    if (root) {
      RecordWriter w(output, "lab");
      w.provenance(input.get(), command_line());
      dem::write_lab_record(w, setup, sample, run);
      w.attribute("/", "run_seconds", secs);
      if (!resume.empty()) {
        w.attribute("/", "resumed_from", resume);
        w.attribute("/", "resumed_at_step", std::int64_t(run.resumed_at));
      }
      w.commit();
      if (!save_sample.empty()) {
        dem::write_sample(save_sample, sample);
        log.info("  sample after the stages: " + save_sample);
      }
    }
    log.info(fmt::format("  {:.3g} s; record: {}", secs, output));
  });
}

} // namespace clastic::app
