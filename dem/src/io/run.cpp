#include "clastic/dem/io/run.hpp"

#include "clastic/core/files.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/io/checkpoint.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace clastic::dem {

void measure_row(const System& s, RunSeries& out) {
  // Love-Weber over contacts and bonds (measure(); Potyondy & Cundall 2004, eq. 21), over the
  // volume the walls enclose in a walled scene.
  const Measures m = measure(s, s.walls.empty() ? 0.0 : walled_volume(s));
  const std::array<double, 6> sig = m.stress;
  long n_intact = 0;
  for (std::size_t k = 0; k < s.bonds.size(); ++k)
    n_intact += s.bonds.alive[k] ? 1 : 0;
  const double e_bond = m.bond_energy;
  const double p = (sig[0] + sig[1] + sig[2]) / 3.0;
  // q = sqrt(3 J2), J2 = ((sxx-syy)^2 + (syy-szz)^2 + (szz-sxx)^2) / 6 + syz^2 + sxz^2 + sxy^2.
  const double j2 = ((sig[0] - sig[1]) * (sig[0] - sig[1]) + (sig[1] - sig[2]) * (sig[1] - sig[2]) +
                     (sig[2] - sig[0]) * (sig[2] - sig[0])) /
                        6.0 +
                    sig[3] * sig[3] + sig[4] * sig[4] + sig[5] * sig[5];
  const EnergyLedger& e = s.energy();
  double wall_work = 0;
  for (const auto& ws : s.wall_states())
    wall_work += ws.work;
  const double row[kSeriesNames.size()] = {double(s.step_count()),
                                           s.time(),
                                           s.dt(),
                                           p,
                                           std::sqrt(3 * j2),
                                           double(m.n_contacts),
                                           m.coordination,
                                           m.porosity,
                                           m.unbalanced,
                                           m.kinetic_energy,
                                           m.strain_energy + e_bond,
                                           e.boundary_work + wall_work,
                                           e.friction,
                                           e.local_damping,
                                           e.viscous,
                                           e.body_work,
                                           double(n_intact),
                                           double(s.bonds.size() - std::size_t(n_intact)),
                                           double(s.n_rebuilds())};
  for (std::size_t c = 0; c < kSeriesNames.size(); ++c)
    out.col[c].push_back(row[c]);
  out.sigma.insert(out.sigma.end(), sig.begin(), sig.end());
  out.n_walls = s.walls.size();
  // Each wall's stress beside the Love-Weber stress along its normal, the wall contacts
  // included, both on the wall's area: in static equilibrium the two are equal (the average stress
  // of a body is the sum of x (x) F over its boundary forces, Love 1927), so their difference
  // measures how far the sample is from equilibrium.
  std::array<double, 6> full = sig;
  for (int c = 0; c < 6; ++c)
    full[std::size_t(c)] += m.stress_walls[std::size_t(c)];
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const double sw = w < s.wall_states().size() ? s.wall_states()[w].stress : 0.0;
    // On the wall's own area (sigma_wall = F_n / area): the Love-Weber normal force of the
    // face, sigma_nn x face area, over that area.
    const double lw =
        normal_stress(full, s.walls[w].normal) * wall_face_area(s, w) / s.walls[w].area;
    out.sigma_wall.push_back(sw);
    out.sigma_wall_lw.push_back(lw);
    out.sigma_wall_difference.push_back(lw != 0 ? (sw - lw) / std::abs(lw) : 0.0);
  }
}

namespace {

void snapshot(const System& s, RunState& st, const RunOutput& out) {
  const std::string file = fmt::format("{}_{:09d}.vtp", out.stem, s.step_count());
  write_vtp((std::filesystem::path(out.snapshot_dir) / file).string(), s);
  st.snapshots.push_back({s.time(), file});
  write_text_atomic((std::filesystem::path(out.snapshot_dir) / (out.stem + ".pvd")).string(),
                    pvd_text(st.snapshots));
}

} // namespace

bool run_scene(Scene& sc, RunState& st, const RunOutput& out, const Log& log) {
  System& s = sc.system;
  const RunControl& ctl = sc.run;
  const bool snapshots = ctl.snapshot_every > 0 && !out.snapshot_dir.empty();
  if (snapshots) {
    std::error_code ec;
    std::filesystem::create_directories(out.snapshot_dir, ec);
    if (ec || !std::filesystem::is_directory(out.snapshot_dir))
      throw IoError(fmt::format("{}: cannot create the snapshot folder: {}", out.snapshot_dir,
                                ec ? ec.message() : "not a folder"));
  }
  if (st.series.rows() == 0) {
    // A fresh run: the initial state is row 0 and snapshot 0.
    measure_row(s, st.series);
    if (snapshots) snapshot(s, st, out);
  }
  using Clock = std::chrono::steady_clock;
  auto last_ckpt = Clock::now();
  const long start = s.step_count();
  Progress progress(log, "dem run", double(ctl.n_steps - start));
  const long progress_every = std::max<long>(1, std::min<long>(ctl.measure_every, 1000));
  while (s.step_count() < ctl.n_steps) {
    s.step();
    const long k = s.step_count();
    if (k % ctl.measure_every == 0 || k == ctl.n_steps) measure_row(s, st.series);
    if (snapshots && (k % ctl.snapshot_every == 0 || k == ctl.n_steps)) snapshot(s, st, out);
    if (!out.checkpoint.empty()) {
      const bool by_step = ctl.checkpoint_every > 0 && k % ctl.checkpoint_every == 0;
      const bool by_time = ctl.checkpoint_minutes > 0 &&
                           std::chrono::duration<double>(Clock::now() - last_ckpt).count() >=
                               60 * ctl.checkpoint_minutes;
      if ((by_step || by_time) && k < ctl.n_steps) {
        write_checkpoint(out.checkpoint, sc, st);
        last_ckpt = Clock::now();
        log.detail(fmt::format("checkpoint at step {}: {}", k, out.checkpoint));
      }
    }
    if (k % progress_every == 0) progress.update(double(k - start));
    if (k == out.stop_at_step) return false;
  }
  progress.finish();
  return true;
}

} // namespace clastic::dem
