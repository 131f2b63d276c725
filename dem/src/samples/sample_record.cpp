// The HDF5 record of a preparation (kind "sample"; docs/soil-samples.md, "Record"):
//   /summary/*   the state reached: e_macro, e_ball, sigma_wall (6, BoxWall order), p,
//                unbalanced, kinetic_energy, box_size (3), coordination, n_contacts,
//                n_grain_contacts, n_wall_contacts, bonds_broken
//   /stages/*    one entry per stage: stage_name, steps, converged, unbalanced, residual_force
//                (the equilibrium force measure: sample_prepare.hpp), kinetic_energy,
//                kinetic_energy_limit, wall_time, bonds_broken
//   /series/*    one row per equilibrium check of any stage: stage (0..3), step (within the
//                stage), time, unbalanced, e_macro, p, kinetic_energy, sigma_wall (rows x 6),
//                bonds_broken
//   /exo/position        exo-sphere centres kept after the expansion (n x 3)
//   /final/*     position (n x 3), radius, grain_id, ball_id of the balls; per bond ball_id
//                (n x 2: ball i, ball j), normal_strength, shear_strength, bond_alive
//   /e_control/* e_control friction at initial_stress > 0 only: one entry per evaluation of the
//                compaction friction search, in the order they ran: compaction_friction,
//                e_compaction (before the friction is restored), e_macro (after: compared with
//                e0), steps, converged, bonds_broken, wall_time; /summary/compaction_friction is
//                the kept one; root attributes e_control_met (0/1), e_control_kept (its index)
#include "clastic/core/record.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"

namespace clastic::dem {

namespace {
std::vector<double> xyz(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& x : v)
    out.insert(out.end(), {x.x, x.y, x.z});
  return out;
}
} // namespace

void write_prepare_record(RecordWriter& w, const PrepareSetup& setup, const PreparedSample& p) {
  for (const auto& v : setup.values)
    w.parameters(v);
  const System& s = p.sample.system;
  const Vec3 L = box_size(s);
  const Measures m = measure(s, L.x * L.y * L.z);
  w.write("summary/e_macro", std::vector<double>{macro_void_ratio(p.sample)});
  w.write("summary/e_ball", std::vector<double>{ball_void_ratio(s)});
  std::vector<double> sw;
  for (const auto& ws : s.wall_states())
    sw.push_back(ws.stress);
  w.write("summary/sigma_wall", sw);
  w.write("summary/p", std::vector<double>{m.pressure});
  w.write("summary/unbalanced", std::vector<double>{m.unbalanced});
  w.write("summary/kinetic_energy", std::vector<double>{m.kinetic_energy});
  w.write("summary/box_size", std::vector<double>{L.x, L.y, L.z});
  w.write("summary/coordination", std::vector<double>{m.coordination});
  const auto one = [](auto x) { return std::vector<std::int64_t>{std::int64_t(x)}; };
  w.write("summary/n_contacts", one(m.n_contacts));
  w.write("summary/n_grain_contacts", one(p.contacts.grain_grain));
  w.write("summary/n_wall_contacts", one(p.contacts.wall));
  w.write("summary/bonds_broken", one(s.bonds.size() - s.bonds.n_intact()));
  w.attribute("/", "n_grains", std::int64_t(p.sample.n_grains));
  w.attribute("/", "n_balls", std::int64_t(s.balls.size()));
  w.attribute("/", "n_bonds", std::int64_t(s.bonds.size()));
  w.attribute("/", "grain_diameter", p.sample.grain_diameter);
  w.attribute("/", "ball_diameter", p.sample.ball_diameter);
  w.attribute("/", "exo_diameter", p.exo_diameter);
  w.attribute("/", "placement_diameter", p.placement_diameter);
  w.attribute("/", "box_edge_e0", p.edge0);
  w.attribute("/", "box_edge_start", p.edge_start);
  w.attribute("/", "seed", std::int64_t(p.sample.seed)); // seeds: glossary "seed"

  std::vector<std::string> names;
  std::vector<std::int64_t> steps, conv, broken;
  std::vector<double> unb, secs, ke, ke_limit, res;
  for (const auto& st : p.stages) {
    names.push_back(st.name);
    steps.push_back(std::int64_t(st.steps));
    conv.push_back(st.converged ? 1 : 0);
    unb.push_back(st.unbalanced);
    res.push_back(st.residual);
    secs.push_back(st.seconds);
    broken.push_back(std::int64_t(st.bonds_broken));
    ke.push_back(st.kinetic_energy);
    ke_limit.push_back(st.kinetic_limit);
  }
  w.write("stages/stage_name", names);
  w.write("stages/steps", steps);
  w.write("stages/converged", conv);
  w.write("stages/unbalanced", unb);
  w.write("stages/residual_force", res);
  w.write("stages/kinetic_energy", ke);
  w.write("stages/kinetic_energy_limit", ke_limit);
  w.write("stages/wall_time", secs);
  w.write("stages/bonds_broken", broken);

  const auto& h = p.history;
  w.write("series/stage", h.stage);
  w.write("series/step", h.step);
  w.write("series/time", h.time);
  w.write("series/unbalanced", h.unbalanced);
  w.write("series/e_macro", h.e_macro);
  w.write("series/p", h.pressure);
  w.write("series/kinetic_energy", h.kinetic_energy);
  w.write("series/sigma_wall", h.sigma_wall, h.stage.size(), 6);
  w.write("series/bonds_broken", h.bonds_broken);

  if (const auto& ev = p.compaction.evaluations; !ev.empty()) {
    std::vector<double> mu, ec, e, ws;
    std::vector<std::int64_t> st, cv, bb;
    for (const auto& x : ev) {
      mu.push_back(x.friction);
      ec.push_back(x.e_compaction);
      e.push_back(x.e);
      st.push_back(std::int64_t(x.steps));
      cv.push_back(x.converged ? 1 : 0);
      bb.push_back(std::int64_t(x.bonds_broken));
      ws.push_back(x.seconds);
    }
    w.write("e_control/compaction_friction", mu);
    w.write("e_control/e_compaction", ec);
    w.write("e_control/e_macro", e);
    w.write("e_control/steps", st);
    w.write("e_control/converged", cv);
    w.write("e_control/bonds_broken", bb);
    w.write("e_control/wall_time", ws);
    w.write("summary/compaction_friction", std::vector<double>{p.compaction.kept().friction});
    w.attribute("/", "e_control_met", std::int64_t(p.compaction.met ? 1 : 0));
    w.attribute("/", "e_control_kept", std::int64_t(p.compaction.best));
  }
  w.write("exo/position", xyz(p.exo_centres), p.exo_centres.size(), 3);
  w.write("final/position", xyz(s.balls.x), s.balls.size(), 3);
  w.write("final/radius", s.balls.r);
  std::vector<std::int64_t> gid(s.balls.grain.begin(), s.balls.grain.end());
  w.write("final/grain_id", gid);
  w.write("final/ball_id", s.balls.id);
  std::vector<std::int64_t> pair;
  pair.reserve(2 * s.bonds.size());
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    pair.push_back(s.balls.id[s.bonds.i[k]]);
    pair.push_back(s.balls.id[s.bonds.j[k]]);
  }
  w.write("final/bonds/ball_id", pair, s.bonds.size(), 2); // (ball i, ball j) per row
  w.write("final/bonds/normal_strength", s.bonds.normal_strength);
  w.write("final/bonds/shear_strength", s.bonds.shear_strength);
  std::vector<std::int64_t> alive(s.bonds.alive.begin(), s.bonds.alive.end());
  w.write("final/bonds/bond_alive", alive);
}

} // namespace clastic::dem
