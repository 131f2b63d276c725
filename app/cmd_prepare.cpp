// `clastic prepare FILE [-o sample.bin]`: prepare a soil sample of crushable grains as the seed
// paper does (docs/soil-samples.md); writes the sample file, an HDF5 record and optionally a
// ParaView snapshot of the prepared state.
#include "commands.hpp"

#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/io/vtk.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace clastic::app {

void add_prepare_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "prepare", "Prepare a soil sample of crushable grains in a walled box (exo-spheres, "
                 "agglomerates, initial stress); writes the sample file and an HDF5 record");
  static std::string file, output, record, vtk, threads_text;
  static bool quiet = false;
  cmd->add_option("file", file, "YAML input with sections grain, bond_strength, sample")
      ->required();
  cmd->add_option("-o,--output", output, "sample file (default: <input stem>.sample)");
  cmd->add_option("-r,--record", record, "HDF5 record (default: <input stem>.h5)");
  cmd->add_option("--vtk", vtk, "also write a ParaView snapshot (.vtp) of the prepared sample");
  cmd->add_option("-t,--threads", threads_text,
                  "OpenMP threads (0: the default); the sample does "
                  "not depend on it");
  cmd->add_flag("-q,--quiet", quiet, "no progress or summary");
  cmd->callback([] {
    const Log log(quiet ? Verbosity::Quiet : Verbosity::Normal);
    const int threads = threads_text.empty() ? 0 : checked_threads("--threads", threads_text);
    if (threads > 0) omp_set_num_threads(threads);
    const auto input = InputFile::load(file);
    const dem::PrepareSetup setup = dem::read_prepare_setup(*input);
    const std::string stem = std::filesystem::path(file).stem().string();
    if (output.empty()) output = stem + ".sample";
    if (record.empty()) record = stem + ".h5";
    // Every output is checked writable before the preparation, not found unwritable after it.
    check_writable_file(output, "sample file (-o)");
    lock_output(output, "sample file (-o)");
    check_writable_file(record, "record (-r)");
    check_writable_file(vtk, "snapshot (--vtk)");
    const auto& sp = setup.sample;
    log.info(fmt::format("prepare: {} grains ({} lattice, d = {:g} m), e0 = {}, exo_ratio {}, "
                         "initial stress {:g} Pa, seed {}",
                         sp.n_grains, dem::lattice_name(setup.grain.lattice),
                         setup.grain.ball_diameter, sp.e0, sp.exo_ratio, sp.initial_stress,
                         setup.seed));
    static const char* names[] = {"placement", "expansion", "strong bonds", "initial stress"};
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    const dem::PreparedSample p = dem::prepare_sample(
        setup,
        [&](const dem::PrepareHistory& h) {
          const auto now = std::chrono::steady_clock::now();
          if (std::chrono::duration<double>(now - last).count() < 5.0) return;
          last = now;
          const std::size_t r = h.stage.size() - 1;
          double sw = 0;
          for (std::size_t k = 0; k < 6; ++k)
            sw += h.sigma_wall[6 * r + k] / 6;
          log.info(fmt::format(
              "  {:>14}: {:>9} steps, unbalanced {:.3e} (target {:.1e}), e {:.4f}, "
              "mean wall stress {:.4g} kPa, {} bonds broken, {:.0f} s",
              names[int(h.stage[r])], h.step[r], h.unbalanced[r], sp.tolerance, h.e_macro[r],
              1e-3 * sw, h.bonds_broken[r], std::chrono::duration<double>(now - t0).count()));
        },
        [&](const dem::CompactionEvaluation& ev) {
          log.info(fmt::format("  e control: compaction friction {:.6g}: e {:.4f} compacted, "
                               "{:.4f} with friction restored (target {} +- {}), {} steps{}",
                               ev.friction, ev.e_compaction, ev.e, sp.e0, sp.e_tolerance, ev.steps,
                               ev.converged ? "" : ", NOT CONVERGED"));
        });
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    dem::write_sample(output, p.sample);
    RecordWriter w(record, "sample");
    w.provenance(input.get(), command_line());
    write_prepare_record(w, setup, p);
    w.attribute("/", "run_seconds", secs);
    w.attribute("/", "threads", std::int64_t(omp_get_max_threads()));
    w.commit();
    if (!vtk.empty()) dem::write_vtp(vtk, p.sample.system);

    const dem::System& s = p.sample.system;
    const dem::Vec3 L = dem::box_size(s);
    const dem::Measures m = dem::measure(s, L.x * L.y * L.z);
    for (const auto& st : p.stages) {
      log.info(fmt::format(
          "  {:>14}: {:>9} steps, {:.3g} s, residual force {:.3e}, kinetic "
          "energy {:.3g} J (bound {:.3g}){}{}",
          st.name, st.steps, st.seconds, st.residual, st.kinetic_energy, st.kinetic_limit,
          st.bonds_broken ? fmt::format(", {} bonds broken", st.bonds_broken) : std::string(),
          st.converged ? "" : "  NOT CONVERGED"));
      if (!st.converged)
        log.warn(fmt::format("stage {} stopped at sample.max_steps = {} before equilibrium",
                             st.name, sp.max_steps));
    }
    const auto& ws = s.wall_states();
    log.info(fmt::format("  {} grains, {} balls, {} bonds ({} broken), box {:.4g} x {:.4g} x "
                         "{:.4g} mm",
                         p.sample.n_grains, s.balls.size(), s.bonds.size(),
                         s.bonds.size() - s.bonds.n_intact(), 1e3 * L.x, 1e3 * L.y, 1e3 * L.z));
    const double e = dem::macro_void_ratio(p.sample);
    log.info(fmt::format("  e macro {:.4f} (target {}), e ball-level {:.4f}", e, sp.e0,
                         dem::ball_void_ratio(s)));
    // e_control friction searches the compaction friction for e = e0 (docs/soil-samples.md,
    // "e0 under an initial stress"); e_control none leaves e where the servo puts it.
    if (const auto& c = p.compaction; !c.evaluations.empty()) {
      log.info(fmt::format("  e control: compaction friction {:.6g} kept ({} of {} "
                           "evaluations, {} steps in all)",
                           c.kept().friction, c.best + 1, c.evaluations.size(),
                           p.stages.back().steps));
      if (!c.met)
        log.warn(fmt::format("e0 = {} not met within e_tolerance {} after {} evaluations "
                             "(sample.compaction_evaluations): the closest, e = {:.4f}, is kept",
                             sp.e0, sp.e_tolerance, c.evaluations.size(), e));
    } else if (sp.initial_stress > 0 && std::abs(e - sp.e0) > 1e-3)
      log.warn(fmt::format("the servo walls moved the box from e0 = {} to e = {:.4f} to reach "
                           "{:g} Pa (sample.e_control: friction searches for e0; "
                           "initial_stress: 0 keeps the e0 box)",
                           sp.e0, e, sp.initial_stress));
    log.info(fmt::format("  contacts: {} between grains, {} within grains (broken bonds), {} "
                         "on the walls",
                         p.contacts.grain_grain, p.contacts.within_grain, p.contacts.wall));
    log.info(fmt::format("  wall stresses [kPa] x {:.2f} {:.2f}, y {:.2f} {:.2f}, z {:.2f} "
                         "{:.2f}; Love-Weber p {:.2f} kPa; coordination {:.2f}",
                         1e-3 * ws[0].stress, 1e-3 * ws[1].stress, 1e-3 * ws[2].stress,
                         1e-3 * ws[3].stress, 1e-3 * ws[4].stress, 1e-3 * ws[5].stress,
                         1e-3 * m.pressure, m.coordination));
    log.info(
        fmt::format("  unbalanced force ratio {:.3e}; wall time {:.3g} s", m.unbalanced, secs));
    log.info("sample: " + output + "; record: " + record +
             (vtk.empty() ? "" : "; snapshot: " + vtk));
  });
}

} // namespace clastic::app
