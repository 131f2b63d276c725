// One platen crushing test on the DEM engine (crush.hpp, docs/grains.md section 5).
#include "clastic/dem/crush/crush.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/engine/system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clastic::dem {

CrushRun crush_grain(const GrainSpec& spec, const BondStrengthSpec& bspec, const PlatenSpec& platen,
                     std::uint64_t seed) {
  const Grain g = build_grain(spec, seed);
  const BondStrengths strength = draw_bond_strengths(bspec, g.bonds.size(), seed);
  const GrainMaterial& mat = spec.material;
  const double d = g.ball_diameter(), r = g.radius, D = g.bounding_diameter;

  System s;
  double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
  for (std::size_t i = 0; i < g.n_balls(); ++i) {
    s.balls.add(static_cast<std::int64_t>(i), g.centres[i], r, mat.density, {}, 0);
    zlo = std::min(zlo, g.centres[i].z - r);
    zhi = std::max(zhi, g.centres[i].z + r);
  }
  s.set_contact_law(mat.contact);
  // Bonds at zero force in the built state: reference distance = d, the touching distance.
  for (std::size_t b = 0; b < g.bonds.size(); ++b)
    s.bonds.add(static_cast<std::uint32_t>(g.bonds[b][0]),
                static_cast<std::uint32_t>(g.bonds[b][1]), d, mat.bond_kn, mat.bond_ks,
                strength.normal_strength[b], strength.shear_strength[b], 0);
  // Platens touching the lowest and highest balls with zero overlap; the upper one moves down.
  Wall lower, upper;
  lower.point = {0, 0, zlo};
  lower.normal = {0, 0, 1};
  upper.point = {0, 0, zhi};
  upper.normal = {0, 0, -1};
  upper.velocity = {0, 0, -platen.speed};
  for (Wall* w : {&lower, &upper}) {
    w->kn = platen.kn;
    w->ks = platen.ks;
    w->friction = platen.friction;
  }
  s.walls = {lower, upper};
  s.set_local_damping(platen.damping);
  s.set_time_step_auto(platen.dt_safety);
  s.set_skin(0.1 * d);
  s.init();

  CrushRun run;
  run.n_balls = g.n_balls();
  run.n_bonds = g.bonds.size();
  run.bounding_diameter = D;
  run.outcome.initial_gap = zhi - zlo;
  FailureDetector detector(platen.drop_fraction, platen.min_peak_ratio * bspec.normal_strength);
  const double travel_max = platen.max_strain * D;
  double travel_stop = travel_max;
  const auto n_bonds = static_cast<double>(g.bonds.size());
  for (long k = 1;; ++k) {
    s.step();
    const double travel = zhi - s.walls[1].point.z;
    // Force by the balls on each wall: up on the upper platen, down on the lower one.
    const double fu = s.wall_states()[1].force.z, fl = -s.wall_states()[0].force.z;
    const double f = 0.5 * (fu + fl);
    if (!detector.failed() && detector.feed(travel, f))
      travel_stop = std::min(travel_max, travel + platen.post_failure_strain * D);
    const bool last = travel >= travel_stop;
    if (k % platen.sample_every == 0 || last) {
      run.curve.displacement.push_back(travel);
      run.curve.force.push_back(f);
      run.curve.force_upper.push_back(fu);
      run.curve.force_lower.push_back(fl);
      run.curve.bonds_broken.push_back(n_bonds - double(s.bonds.n_intact()));
    }
    if (last) break;
    if (!std::isfinite(f))
      throw NumericalError(
          fmt::format("crush of grain seed {}: platen force is {} at step {}", seed, f, k));
  }
  run.steps = s.step_count();
  run.dt = s.dt();
  run.breaks = s.break_events();

  CrushOutcome& o = run.outcome;
  o.seed = seed;
  o.failed = detector.failed();
  o.peak_force = detector.peak_force();
  o.peak_displacement = detector.peak_displacement();
  // sigma = F / D^2 (McDowell & Bolton 1998, with the grain's bounding diameter as its size).
  o.strength = o.peak_force / (D * D);
  o.bonds_broken = static_cast<std::int32_t>(s.bonds.size() - s.bonds.n_intact());
  // Fragments: connected pieces over the intact bonds (the engine keeps its own bond order).
  std::vector<Bond> bl(s.bonds.size());
  for (std::size_t b = 0; b < s.bonds.size(); ++b)
    bl[b] = {static_cast<std::int32_t>(s.bonds.i[b]), static_cast<std::int32_t>(s.bonds.j[b])};
  const auto piece = connected_pieces(g.n_balls(), bl, s.bonds.alive);
  const auto n_pieces = static_cast<std::size_t>(*std::max_element(piece.begin(), piece.end()) + 1);
  run.fragment_sizes.assign(n_pieces, 0);
  for (auto p : piece)
    ++run.fragment_sizes[static_cast<std::size_t>(p)];
  std::sort(run.fragment_sizes.begin(), run.fragment_sizes.end(), std::greater<>());
  o.n_fragments = static_cast<std::int32_t>(n_pieces);
  o.largest_fragment = run.fragment_sizes.front();
  return run;
}

} // namespace clastic::dem
