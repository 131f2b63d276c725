// `clastic lab`: the sample, the stages in order, the fan; the record (lab_input.hpp,
// docs/lab-tests.md "Records").
#include "clastic/core/error.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/io/run.hpp"
#include "clastic/dem/io/vtk.hpp"
#include "clastic/dem/lab/lab_checkpoint.hpp"
#include "clastic/dem/lab/lab_input.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

namespace clastic::dem {

namespace {
// A ball further outside the walls' box than one box edge on any axis has escaped through a
// wall: it stops the run naming it (System::set_escape_bounds) instead of running on without it.
void bound_by_walls(System& s) {
  Vec3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = s.walls[std::size_t(2 * a)].point[a];
    hi[a] = s.walls[std::size_t(2 * a + 1)].point[a];
  }
  const Vec3 len = hi - lo;
  s.set_escape_bounds(lo - len, hi + len);
}
} // namespace

Sample lab_sample(const LabSetup& setup) {
  if (setup.sample_file.empty()) {
    Sample g = grid_sample(setup.grid, setup.control.walls);
    bound_by_walls(g.system);
    return g;
  }
  Sample s = read_sample(setup.sample_file);
  if (s.system.walls.size() != 6)
    throw IoError(fmt::format("{}: {} walls, not the six of a sample box", setup.sample_file,
                              s.system.walls.size()));
  configure_lab_walls(s.system, setup.control.walls);
  if (setup.strength_override) redraw_bond_strengths(s, *setup.strength_override);
  // sample.damping / sample.dt_safety given beside the file replace the saved settings
  // (values.front() is the `sample` table: read_lab_setup pushes it first).
  if (!setup.values.empty()) {
    const ParamValues& sv = setup.values.front();
    if (sv.given("damping")) s.system.set_local_damping(sv.real("damping"));
    if (sv.given("dt_safety")) {
      sv.require(!s.system.effects().density_scaling, "dt_safety",
                 "the sample file runs with density scaling (a fixed step)",
                 "no dt_safety beside a density-scaled sample");
      s.system.set_time_step_auto(sv.real("dt_safety"));
    }
  }
  bound_by_walls(s.system);
  return s;
}

void redraw_bond_strengths(Sample& s, const BondStrengthSpec& spec) {
  const BondList& b = s.system.bonds;
  // Bond count per grain first (a grain's draw depends on it), then the draws in bond order.
  std::vector<std::size_t> count(std::size_t(std::max(s.n_grains, 0)), 0);
  for (std::size_t k = 0; k < b.size(); ++k) {
    const std::int32_t g = b.grain[k];
    if (g < 0 || g >= s.n_grains)
      throw IoError(fmt::format("bond_strength beside a sample file: bond {} belongs to grain {} "
                                "(the sample has grains 0 .. {})",
                                k, g, s.n_grains - 1));
    if (!b.alive[k])
      throw IoError(fmt::format("bond_strength beside a sample file: bond {} of grain {} is "
                                "broken; strengths can be redrawn only on an intact sample (a "
                                "prepared one, not a state saved after loading)",
                                k, g));
    ++count[std::size_t(g)];
  }
  std::vector<BondStrengths> draw(count.size());
  for (std::size_t g = 0; g < count.size(); ++g)
    draw[g] = draw_bond_strengths(spec, count[g], population_seed(s.seed, g));
  std::vector<std::size_t> next(count.size(), 0);
  std::vector<double> normal(b.size()), shear(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    const auto g = std::size_t(b.grain[k]);
    const std::size_t j = next[g]++;
    normal[k] = draw[g].normal_strength[j];
    shear[k] = draw[g].shear_strength[j];
  }
  s.system.set_bond_strengths(normal, shear);
}

LabRun run_lab(const LabSetup& setup, Sample& sample, const Log* log, const LabCheckpoints* ck,
               const std::string& resume) {
  LabRun run;
  LabReference ref;
  LabProgress at; // where the run stands: restored from the checkpoint, or the start
  if (!resume.empty()) {
    if (!ck) throw IoError("run_lab: --resume needs the checkpoint settings");
    read_lab_checkpoint(resume, *ck, sample, at);
    if (at.stage > setup.stages.size())
      throw IoError(fmt::format("{}: checkpoint corrupt (stage {} of {})", resume, at.stage,
                                setup.stages.size()));
    ref.length0 = at.length0;
    ref.max_p = at.max_p;
    run.series = std::move(at.series);
    run.stages = std::move(at.stages);
    run.resumed_at = sample.system.step_count();
    if (log)
      log->info(fmt::format("lab: resumed {} at step {} ({})", resume, run.resumed_at,
                            at.stage < setup.stages.size()
                                ? fmt::format("stage {}", setup.stages[at.stage].name)
                                : std::string("the fan's branch point")));
  } else {
    ref.length0 = box_size(sample.system);
  }
  const bool root = mpi::rank() == 0;
  // Before the fan every rank runs the same stages; rank 0 writes their checkpoints.
  const bool keep = ck && ck->writes() && root;
  std::unique_ptr<LabSnapshots> snaps;
  if (setup.control.snapshot_every > 0 && !setup.control.snapshot_dir.empty()) {
    snaps = std::make_unique<LabSnapshots>(setup.control.snapshot_dir, "lab", at.snapshots);
    if (resume.empty()) snaps->add(sample.system);
    ref.snapshots = snaps.get();
  }
  auto progress_of = [&](std::size_t i) {
    LabProgress p;
    p.stage = i;
    p.length0 = ref.length0;
    p.max_p = ref.max_p;
    p.series = run.series;
    p.stages = run.stages;
    if (snaps) p.snapshots = snaps->entries();
    return p;
  };
  using Clock = std::chrono::steady_clock;
  auto last_write = Clock::now();
  const bool tty = log && isatty(fileno(log->stream())) != 0;
  for (std::size_t i = at.stage; i < setup.stages.size(); ++i) {
    const Stage& st = setup.stages[i];
    StageCursor cursor = i == at.stage ? at.cursor : StageCursor{};
    StageHooks hooks;
    std::unique_ptr<Progress> bar;
    double f0 = -1;
    if (log) {
      bar = std::make_unique<Progress>(*log, fmt::format("  stage {}", st.name), 1.0);
      // ETA from the fraction done in this session (a resumed stage starts part-way).
      hooks.progress = [&](double f) {
        if (f0 < 0) f0 = f;
        bar->update(f0 < 1 ? (f - f0) / (1 - f0) : 1.0);
      };
    }
    if (ck)
      hooks.after_step = [&](const StageCursor& c) {
        const long step = sample.system.step_count();
        const bool by_step = ck->every > 0 && step % ck->every == 0;
        const bool by_time =
            ck->minutes > 0 &&
            std::chrono::duration<double>(Clock::now() - last_write).count() >= 60 * ck->minutes;
        if (keep && (by_step || by_time)) {
          LabProgress p = progress_of(i);
          p.cursor = c;
          write_lab_checkpoint(*ck, sample, p);
          last_write = Clock::now();
          // On a terminal the line may hold the progress bar: write over it (it is redrawn).
          if (log) {
            const std::string line = fmt::format("  checkpoint at step {}: {}", step, ck->path);
            log->info(tty ? fmt::format("\r{:<72}", line) : line);
          }
        }
        return !(ck->stop_at_step >= 0 && step >= ck->stop_at_step);
      };
    StageResult r;
    if (!run_stage(sample, st, int(i), setup.control, ref, run.series, cursor, hooks, r)) {
      run.complete = false;
      return run;
    }
    if (bar) bar->finish();
    run.stages.push_back(r);
    if (log)
      log->info(fmt::format("  stage {} ({}): {} after {} steps, p = {:.4g} MPa, q = {:.4g} MPa, "
                            "breakage {:.4g} %, {:.3g} s",
                            r.name, stage_kind_name(st.kind), r.stop_reason, r.steps,
                            run.series["p"].back() * 1e-6, run.series["q"].back() * 1e-6,
                            100 * run.series["breakage"].back(), r.wall_seconds));
  }
  if (!setup.fan.empty()) {
    // The branch point: kept, so that a resumed run starts the fan here without the stages.
    const bool at_branch = !resume.empty() && at.stage == setup.stages.size();
    if (keep && !at_branch) {
      write_lab_checkpoint(*ck, sample, progress_of(setup.stages.size()));
      if (log)
        log->info(fmt::format("  checkpoint at the fan's branch point (step {}): {}",
                              sample.system.step_count(), ck->path));
    }
    const auto t0 = std::chrono::steady_clock::now();
    ref.snapshots = nullptr; // each probe writes its own series
    // Probe checkpoints count only when the fan itself was resumed: a fan started in this
    // session removes stale ones of an earlier run.
    FanOutcome fan = run_fan(sample, setup.fan, setup.control, ref, setup.threads, ck,
                             at_branch ? resume : std::string(), log);
    if (!fan.complete) {
      run.complete = false;
      return run;
    }
    run.probes = std::move(fan.probes);
    run.fan_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (log)
      for (const auto& pr : run.probes)
        log->info(fmt::format("  probe {}: {} after {} steps, p = {:.4g} MPa, q = {:.4g} MPa, "
                              "further breakage {:.4g} points, {:.3g} s",
                              pr.stage.name, pr.stage.stop_reason, pr.stage.steps,
                              pr.series["p"].back() * 1e-6, pr.series["q"].back() * 1e-6,
                              100 * (pr.series["breakage"].back() - pr.series["breakage"].front()),
                              pr.stage.wall_seconds));
  }
  return run;
}

namespace {

void write_series(RecordWriter& w, const std::string& group, const LabSeries& s) {
  for (std::size_t c = 0; c < kLabColumns.size(); ++c)
    w.write(group + "/" + kLabColumns[c], s.col[c]);
  w.write(group + "/sigma", s.sigma, s.rows(), 6);
  w.write(group + "/sigma_wall", s.sigma_wall, s.rows(), 6);
  w.attribute("/" + group, "sigma_wall_columns", "walls x-, x+, y-, y+, z-, z+ (BoxWall order)");
  w.attribute("/" + group, "sigma_note",
              "Love-Weber stress over contacts, bonds and wall contacts; p, q, sigma_1..3 are wall "
              "stresses (force / current face area)");
}

} // namespace

void write_lab_record(RecordWriter& w, const LabSetup& setup, const Sample& sample,
                      const LabRun& run) {
  for (const auto& v : setup.values)
    w.parameters(v);
  const System& s = sample.system;
  write_series(w, "series", run.series);
  std::vector<std::string> type, name, reason;
  std::vector<std::int64_t> first, last, steps;
  std::vector<double> secs;
  for (std::size_t i = 0; i < run.stages.size(); ++i) {
    type.push_back(stage_kind_name(setup.stages[i].kind));
    name.push_back(run.stages[i].name);
    reason.push_back(run.stages[i].stop_reason);
    first.push_back(std::int64_t(run.stages[i].first_row));
    last.push_back(std::int64_t(run.stages[i].last_row));
    steps.push_back(std::int64_t(run.stages[i].steps));
    secs.push_back(run.stages[i].wall_seconds);
  }
  w.write("stages/stage_type", type);
  w.write("stages/stage_name", name);
  w.write("stages/stop_reason", reason);
  w.write("stages/first_row", first);
  w.write("stages/last_row", last);
  w.write("stages/steps", steps);
  w.write("stages/wall_time", secs);
  // Breaks of the stages before the fan (the probes' own are under /probes/<name>/breaks).
  write_break_events(w, "breaks", s.break_events());
  for (std::size_t k = 0; k < run.probes.size(); ++k) {
    const ProbeResult& pr = run.probes[k];
    const Stage& st = setup.fan[k];
    const std::string g = "probes/" + pr.stage.name;
    write_series(w, g + "/series", pr.series);
    write_break_events(w, g + "/breaks", pr.breaks);
    w.attribute("/" + g, "dp", st.dp);
    w.attribute("/" + g, "dq", st.dq);
    const double a1 = st.dp + 2.0 / 3.0 * st.dq;
    const bool strain =
        st.control == ProbeControl::Strain || (st.control == ProbeControl::Auto && a1 > 0);
    w.attribute("/" + g, "control", strain ? "strain" : "stress");
    w.attribute("/" + g, "stop_reason", pr.stage.stop_reason);
    w.attribute("/" + g, "steps", std::int64_t(pr.stage.steps));
    w.attribute("/" + g, "wall_time", pr.stage.wall_seconds);
  }
  if (!run.probes.empty()) {
    w.attribute("/probes", "fan", setup.fan_name);
    w.attribute("/probes", "fan_wall_time", run.fan_seconds);
    w.attribute("/probes", "mpi_ranks", std::int64_t(mpi::size()));
  }
  w.attribute("/", "n_grains", std::int64_t(sample.n_grains));
  w.attribute("/", "grain_diameter", sample.grain_diameter);
  w.attribute("/", "ball_diameter", sample.ball_diameter);
  w.attribute("/", "n_balls", std::int64_t(s.balls.size()));
  w.attribute("/", "n_bonds", std::int64_t(s.bonds.size()));
  w.attribute("/", "sample_seed", std::int64_t(sample.seed)); // seeds: glossary "seed"
  w.attribute("/", "sample_source", setup.sample_file.empty() ? "grid" : setup.sample_file);
}

} // namespace clastic::dem
