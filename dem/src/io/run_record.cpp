// The HDF5 record of a DEM run (docs/dem-scenes.md, "Record layout").
#include "clastic/dem/io/run.hpp"

#include <fmt/format.h>

namespace clastic::dem {

void write_break_events(RecordWriter& w, const std::string& group,
                        const std::vector<BreakEvent>& ev) {
  std::vector<double> time, pos, fn, fs;
  std::vector<std::int64_t> step, ids, grain, mode;
  for (const auto& e : ev) {
    step.push_back(e.step);
    time.push_back(e.time);
    ids.insert(ids.end(), {e.ball_i, e.ball_j});
    grain.push_back(e.grain);
    mode.push_back(std::int64_t(e.mode));
    pos.insert(pos.end(), {e.position.x, e.position.y, e.position.z});
    fn.push_back(e.fn);
    fs.push_back(e.fs);
  }
  w.write(group + "/step", step);
  w.write(group + "/time", time);
  w.write(group + "/ball_id", ids, ev.size(), 2); // (ball i, ball j) per row
  w.write(group + "/grain_id", grain);
  w.write(group + "/mode", mode); // 0 tensile, 1 shear
  w.write(group + "/position", pos, ev.size(), 3);
  w.write(group + "/normal_force", fn); // at the break, compression positive
  w.write(group + "/shear_force", fs);  // |F_s| at the break
  w.attribute("/" + group, "mode_codes", "0 tensile, 1 shear");
}

void write_run_record(RecordWriter& w, const Scene& sc, const RunState& st) {
  const System& s = sc.system;
  for (const auto& v : sc.values)
    w.parameters(v);
  const RunSeries& r = st.series;
  for (std::size_t c = 0; c < kSeriesNames.size(); ++c)
    w.write(std::string("series/") + kSeriesNames[c], r.col[c]);
  w.write("series/sigma", r.sigma, r.rows(), 6);
  if (r.n_walls > 0) {
    w.write("series/sigma_wall", r.sigma_wall, r.rows(), r.n_walls);
    w.write("series/sigma_wall_lw", r.sigma_wall_lw, r.rows(), r.n_walls);
    w.write("series/sigma_wall_difference", r.sigma_wall_difference, r.rows(), r.n_walls);
  }

  // Break events, one row each, in the order they happened.
  if (s.effects().bonds) write_break_events(w, "breaks", s.break_events());

  // Final state of every ball.
  const std::size_t n = s.balls.size();
  std::vector<double> x, v, om;
  for (std::size_t b = 0; b < n; ++b) {
    x.insert(x.end(), {s.balls.x[b].x, s.balls.x[b].y, s.balls.x[b].z});
    v.insert(v.end(), {s.balls.v[b].x, s.balls.v[b].y, s.balls.v[b].z});
    om.insert(om.end(), {s.balls.w[b].x, s.balls.w[b].y, s.balls.w[b].z});
  }
  w.write("final/position", x, n, 3);
  w.write("final/velocity", v, n, 3);
  w.write("final/spin", om, n, 3);
  w.write("final/radius", s.balls.r);
  w.write("final/ball_id", s.balls.id);
  std::vector<std::int64_t> g(s.balls.grain.begin(), s.balls.grain.end());
  w.write("final/grain_id", g);
  if (s.effects().bonds) {
    std::vector<std::int64_t> alive(s.bonds.alive.begin(), s.bonds.alive.end());
    w.write("final/bond_alive", alive);
  }
  w.attribute("/", "n_balls", std::int64_t(n));
  w.attribute("/", "n_bonds", std::int64_t(s.bonds.size()));
  w.attribute("/", "n_rebuilds", std::int64_t(s.n_rebuilds()));
  const auto [mx, mean] = s.mass_scale();
  w.attribute("/", "mass_scale_max", mx);
  w.attribute("/", "mass_scale_mean", mean);
  w.attribute("/", "dt_final", s.dt());
}

} // namespace clastic::dem
