// Steps 2-4 of the preparation (sample_prepare.hpp, docs/soil-samples.md): exo-sphere expansion,
// replacement by agglomerates under strong bonds, servo walls to the initial stress.
#include "clastic/dem/samples/sample_prepare.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/engine/random.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace clastic::dem {

namespace {

using Clock = std::chrono::steady_clock;

// Seed of the placement draws: a tag far from population_seed's per-grain streams.
constexpr std::uint64_t kPlacementStream = 0x706C616365000000ULL; // "place"

/// Six walls of the cube [0, edge]^3 in BoxWall order, normals inward.
std::vector<Wall> cube_walls(double edge, double kn, double ks, double mu) {
  std::vector<Wall> w(6);
  for (int a = 0; a < 3; ++a) {
    Wall& lo = w[std::size_t(2 * a)];
    Wall& hi = w[std::size_t(2 * a + 1)];
    lo.point = {};
    lo.normal = {};
    lo.normal[a] = 1;
    hi.point = {};
    hi.point[a] = edge;
    hi.normal = {};
    hi.normal[a] = -1;
  }
  for (auto& x : w) {
    x.kn = kn;
    x.ks = ks;
    x.friction = mu;
    x.area = edge * edge;
  }
  return w;
}

/// Each wall's area is the face of the current box it bounds (the servo divides by it).
void update_wall_areas(System& s) {
  const Vec3 L = box_size(s);
  const double area[3] = {L.y * L.z, L.x * L.z, L.x * L.y};
  for (int k = 0; k < 6; ++k)
    s.walls[std::size_t(k)].area = area[k / 2];
}

double box_volume(const System& s) {
  const Vec3 L = box_size(s);
  return L.x * L.y * L.z;
}

/// Bounding diameter D of the grain type without omission: 2 (max |site| + d / 2), 5 d for
/// HCP-57 (grain.hpp). Omission changes a grain's own D a little; the sample's D is the type's.
double nominal_grain_diameter(const GrainSpec& spec) {
  const auto sites = lattice_sphere(spec.lattice, spec.ball_diameter, spec.cutoff_ratio);
  double rmax = 0;
  for (const auto& x : sites)
    rmax = std::max(rmax, norm(x));
  return 2.0 * rmax + spec.ball_diameter;
}

} // namespace

double kinetic_energy_limit(const System& s, double d, double kinetic_tolerance) {
  double mass = 0;
  for (double m : s.balls.m)
    mass += m;
  const double v_ref = kinetic_tolerance * d / s.dt();
  return 0.5 * mass * v_ref * v_ref;
}

// Why (sample_prepare.hpp): a ball's spin enters the forces only through the tangential relative
// velocity v_t = v_r - (v_r . n) n + n x (r_i w_i + r_j w_j) of those of its interactions that
// carry a tangential force (contact_linear.hpp; the bond's shear spring likewise), and local
// damping acts on it only through the torque, -alpha |T_k| sgn(w_k). A ball with no such
// interaction keeps its spin for ever; one whose interactions all lie along one normal n keeps
// the component of w along n (n x w = 0), a twist about a lone bond or contact. Measured
// (docs/soil-samples.md, "Spin that nothing resists"): a ball whose bonds had all broken in the
// frictionless compaction, alone in a pore, spinning at 4.4e4 rad/s, held 6.15 x the at-rest
// bound of the kinetic energy for 1.4 million steps while the forces balanced to 1e-10.
double remove_unresisted_spin(System& s) {
  constexpr double kParallel = 1e-9; // |n_1 x n_k| below which two normals are one axis
  const std::size_t n = s.balls.size();
  std::vector<Vec3> axis(n, Vec3{});
  std::vector<std::uint8_t> held(n, 0); // 0: free, 1: one axis (axis[b]), 2: held about all
  const auto couple = [&](std::size_t b, const Vec3& d) {
    if (held[b] == 2) return;
    const Vec3 u = d * (1.0 / norm(d));
    if (held[b] == 0) {
      axis[b] = u;
      held[b] = 1;
    } else if (norm(cross(axis[b], u)) > kParallel) {
      held[b] = 2;
    }
  };
  const BondList& bonds = s.bonds;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!bonds.alive[k] || !(bonds.ks[k] > 0)) continue;
    const Vec3 d = s.balls.x[bonds.i[k]] - s.balls.x[bonds.j[k]];
    couple(bonds.i[k], d);
    couple(bonds.j[k], d);
  }
  if (s.effects().tangential && is_tangential(s.contact_law())) {
    const PairList& pairs = s.pairs();
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      const auto i = pairs.i[q], j = pairs.j[q];
      const Vec3 d = s.pair_separation(q);
      if (norm(d) < s.balls.r[i] + s.balls.r[j]) {
        couple(i, d);
        couple(j, d);
      }
    }
  }
  for (const Wall& w : s.walls) {
    const bool tangential =
        std::visit([&w](const auto& law) { return law.wall(w).tangential(); }, s.contact_law());
    if (!tangential) continue;
    for (std::size_t b = 0; b < n; ++b)
      if (dot(s.balls.x[b] - w.point, w.normal) < s.balls.r[b]) couple(b, w.normal);
  }
  double energy = 0;
  for (std::size_t b = 0; b < n; ++b) {
    if (held[b] == 2) continue;
    Vec3& w = s.balls.w[b];
    const Vec3 free = held[b] == 0 ? w : dot(w, axis[b]) * axis[b];
    energy += 0.5 * dot(free, free) / s.balls.inv_i[b];
    w -= free;
  }
  return energy;
}

namespace {

/// The stages by their index in PreparedSample::stages, which /series/stage stores per check
/// (docs/soil-samples.md numbers them from 1: placement is stage 1 there, index 0 here).
enum StageIndex : int { kPlacement = 0, kExpansion = 1, kStrongBonds = 2, kInitialStress = 3 };

class Stages {
public:
  Stages(const PrepareSetup& setup, PreparedSample& out, const PrepareProgress& progress,
         const CompactionProgress& on_evaluation)
      : su_(setup), sp_(setup.sample), out_(out), progress_(progress),
        on_evaluation_(on_evaluation), hist_(&out.history) {}

  /// One equilibrium check: measures into the history; returns the unbalanced ratio.
  Measures check(const System& s, StageIndex stage, long steps, long broken_before) {
    const Measures m = measure(s, box_volume(s));
    auto& h = *hist_;
    h.stage.push_back(stage);
    h.step.push_back(double(steps));
    h.time.push_back(s.time());
    h.unbalanced.push_back(m.unbalanced);
    h.e_macro.push_back(void_ratio(s));
    h.pressure.push_back(m.pressure);
    h.kinetic_energy.push_back(m.kinetic_energy);
    for (std::size_t k = 0; k < 6; ++k)
      h.sigma_wall.push_back(s.wall_states()[k].stress);
    h.bonds_broken.push_back(double(s.bonds.size() - s.bonds.n_intact() + broken_before));
    if (progress_) progress_(h);
    return m;
  }

  /// Macro void ratio of the box of `s` (sample.hpp: grains as spheres of D).
  double void_ratio(const System& s) const {
    const double vs =
        su_.sample.n_grains * std::numbers::pi * std::pow(out_.sample.grain_diameter, 3) / 6.0;
    return box_volume(s) / vs - 1.0;
  }

  /// Equilibrium (sample_prepare.hpp): the residual force measure below `tolerance` and the
  /// kinetic energy below its bound, both set in the stage's report by cycle() at the check.
  bool at_rest(const Measures& m, const StageReport& rep) const {
    return rep.residual < sp_.tolerance && m.kinetic_energy <= rep.kinetic_limit;
  }

  /// Mean resultant ball force over max(mean contact force, kn kinetic_tolerance d): the
  /// unbalanced ratio where the contacts carry more than an overlap of kinetic_tolerance d would.
  double residual(const System& s, const Measures& m, double kn, double d) const {
    double fb = 0;
    for (const Vec3& f : s.balls.f)
      fb += norm(f);
    fb /= double(std::max<std::size_t>(1, s.balls.size()));
    const double fc = m.unbalanced > 0 ? fb / m.unbalanced : 0.0; // mean contact force
    return fb / std::max(fc, kn * sp_.kinetic_tolerance * d);
  }

  /// Cycle `s` until `done(measures)` holds at a check or max_steps pass; d and kn are the
  /// diameter and contact stiffness of the rest criterion (the exo-spheres' or the balls').
  template <class Done>
  void cycle(System& s, StageIndex stage, double d, double kn, StageReport& rep, Done&& done) {
    for (long k = 1; k <= sp_.max_steps; ++k) {
      if (stage == kInitialStress) update_wall_areas(s);
      s.step();
      ++rep.steps;
      if (k % sp_.check_every != 0) continue;
      // At the stress (stage 4), where bonds break and may leave a ball with nothing to stop
      // its spin: that spin is taken out before the at-rest check (remove_unresisted_spin).
      if (stage == kInitialStress) (void)remove_unresisted_spin(s);
      const Measures m = check(s, stage, rep.steps, 0);
      rep.unbalanced = m.unbalanced;
      rep.kinetic_energy = m.kinetic_energy;
      rep.kinetic_limit = kinetic_energy_limit(s, d, sp_.kinetic_tolerance);
      rep.residual = residual(s, m, kn, d);
      if (!std::isfinite(m.unbalanced) || !std::isfinite(m.kinetic_energy))
        throw NumericalError(fmt::format("sample preparation, stage {}: the state is not finite "
                                         "after {} steps (time step too large?)",
                                         rep.name, rep.steps));
      if (done(m)) {
        rep.converged = true;
        return;
      }
    }
  }

  void run() {
    const GrainSpec& gs = su_.grain;
    const GrainMaterial& mat = gs.material;
    const std::int32_t n = sp_.n_grains;
    const double D = nominal_grain_diameter(gs);
    out_.sample.n_grains = n;
    out_.sample.grain_diameter = D;
    out_.sample.ball_diameter = gs.ball_diameter;
    out_.sample.seed = su_.seed;
    out_.sample.input = su_.input;
    const double edge = box_edge_for(n, D, sp_.e0);
    out_.edge0 = edge;
    out_.edge_start = edge;
    const bool friction_control =
        sp_.initial_stress > 0 && sp_.e_control == SampleSpec::EControl::Friction;
    const double dexo = sp_.exo_ratio * D;
    out_.exo_diameter = dexo;

    // 1. Placement, at a diameter whose solid fraction random addition can reach.
    auto t0 = Clock::now();
    const double phi_exo = n * std::numbers::pi * std::pow(dexo, 3) / 6.0 / std::pow(edge, 3);
    double dplace = phi_exo > sp_.placement_fraction
                        ? dexo * std::cbrt(sp_.placement_fraction / phi_exo)
                        : dexo;
    // In a small box the walls keep the centres out of a layer d/2 thick, and random addition
    // jams earlier than in bulk: where it does, the spheres are placed smaller still (diameter
    // x 0.9 per retry, 20 retries at most, each from its own seed stream) and expanded further.
    std::vector<Vec3> centres;
    for (int retry = 0;; ++retry) {
      try {
        centres = place_spheres(n, dplace, edge,
                                derive_seed(su_.seed, kPlacementStream + std::uint64_t(retry)),
                                sp_.placement_attempts);
        break;
      } catch (const NumericalError&) {
        if (retry == 20) throw;
        dplace *= 0.9;
      }
    }
    out_.placement_diameter = dplace;
    StageReport place{"placement"};
    place.converged = true;
    place.seconds = seconds_since(t0);
    out_.stages.push_back(place);

    // 2. Expansion of the exo-spheres with the preparation contact law (paper: shear stiffness
    //    and friction zero, normal stiffness x100), then equilibrium.
    t0 = Clock::now();
    StageReport expand{"expansion"};
    {
      System s;
      const double rho = mat.density;
      const double mass = rho * std::numbers::pi * std::pow(dexo, 3) / 6.0;
      for (std::int32_t k = 0; k < n; ++k) {
        s.balls.add(k, centres[std::size_t(k)], 0.5 * dplace, rho, {}, k);
        s.balls.set_mass(std::size_t(k), mass);
      }
      // The grains' law, stiffness x stiffness_factor, without tangential force; kn the
      // exo-spheres' free stiffness (linear: stiffness_factor x kn).
      s.set_contact_law(
          without_tangential(with_stiffness_factor(mat.contact, sp_.stiffness_factor)));
      const double kn = free_stiffness(s.contact_law(), 0.5 * dexo);
      s.walls = cube_walls(edge, kn, 0, 0);
      s.box.lo = {};
      s.box.hi = {edge, edge, edge};
      s.set_local_damping(sp_.damping);
      s.set_time_step_auto(sp_.dt_safety);
      s.set_skin(0.05 * dexo);
      if (su_.min_parallel) s.set_min_parallel(su_.min_parallel);
      s.init();
      // Linear growth of the diameter; the neighbour list and the time step are rebuilt with
      // every radius update (init), every `regrow` steps.
      const long grow = dplace < dexo ? sp_.expansion_steps : 0;
      const long regrow = 20;
      for (long k = 1; k <= grow; ++k) {
        if (k % regrow == 0 || k == grow) {
          const double r = 0.5 * (dplace + (dexo - dplace) * double(k) / double(grow));
          for (auto& x : s.balls.r)
            x = r;
          s.init();
        }
        s.step();
        ++expand.steps;
        if (k % sp_.check_every == 0) check(s, kExpansion, expand.steps, 0);
      }
      // Equilibrium: at rest, also where the exo-spheres are loose (no contact), so that the
      // centres kept are those of spheres that have stopped moving.
      cycle(s, kExpansion, dexo, kn, expand, [&](const Measures& m) { return at_rest(m, expand); });
      centres = s.balls.x;
    }
    out_.exo_centres = centres;
    expand.seconds = seconds_since(t0);
    out_.stages.push_back(expand);

    // 3. Agglomerates at the centres, randomly rotated, with strong bonds; walls fixed.
    t0 = Clock::now();
    StageReport strong{"strong_bonds"};
    System& g = out_.sample.system;
    for (std::int32_t i = 0; i < n; ++i) {
      const std::uint64_t seed_i = population_seed(su_.seed, std::size_t(i));
      const Grain gr = build_grain(gs, seed_i);
      const BondStrengths bs = draw_bond_strengths(su_.bonds, gr.bonds.size(), seed_i);
      const auto base = static_cast<std::uint32_t>(g.balls.size());
      for (std::size_t j = 0; j < gr.n_balls(); ++j)
        g.balls.add(std::int64_t(base + j), centres[std::size_t(i)] + gr.centres[j], gr.radius,
                    mat.density, {}, i);
      // Bonds at zero force in the built state (reference distance d, the touching distance);
      // out_'s strengths are in the order added, as System::set_bond_strengths takes them.
      for (std::size_t b = 0; b < gr.bonds.size(); ++b) {
        g.bonds.add(base + std::uint32_t(gr.bonds[b][0]), base + std::uint32_t(gr.bonds[b][1]),
                    gr.ball_diameter(), mat.bond_kn, mat.bond_ks,
                    bs.normal_strength[b] * sp_.bond_factor, bs.shear_strength[b] * sp_.bond_factor,
                    i);
        out_.normal_strength.push_back(bs.normal_strength[b]);
        out_.shear_strength.push_back(bs.shear_strength[b]);
      }
    }
    out_.n_bonds = g.bonds.size();
    // The grains' law at relax_friction (0: without tangential force); kn the balls' free
    // stiffness, for the walls and the rest criterion (linear: the law's kn).
    const bool relax_t = sp_.relax_friction > 0;
    const ContactLaw relax_law =
        relax_t ? with_friction(mat.contact, sp_.relax_friction) : without_tangential(mat.contact);
    const double kn = ball_kn();
    g.set_contact_law(relax_law);
    g.walls = cube_walls(edge, kn, 0, 0);
    g.box.lo = {};
    g.box.hi = {edge, edge, edge};
    g.set_local_damping(sp_.damping);
    g.set_drag(sp_.relax_drag); // grains in flight slowed (0: none); cleared after the stage
    g.set_time_step_auto(sp_.dt_safety);
    g.set_skin(0.1 * gs.ball_diameter);
    if (su_.min_parallel) g.set_min_parallel(su_.min_parallel);
    g.init();
    // The grains overlap where the exo-spheres (exo_ratio D) were packed tighter than the
    // grains' extent: up to (1 - exo_ratio) D between balls of neighbours. Released at once
    // with the full kn, such an overlap throws balls off at about delta sqrt(kn / m) (hundreds of
    // m/s for 0.1 d); so the contact (and wall) stiffness grows geometrically from
    // kn x relax_stiffness_start to kn over relax_steps, the time step following it, and the
    // overlaps relax quasi-statically.
    const long ramp = sp_.relax_steps;
    const long ramp_every = 100;
    for (long k = 0; k < ramp; ++k) {
      if (k % ramp_every == 0) {
        const double f = std::pow(sp_.relax_stiffness_start, 1.0 - double(k) / double(ramp));
        g.set_contact_law(with_stiffness_factor(relax_law, f));
        for (auto& w : g.walls)
          w.kn = f * kn;
        g.init();
      }
      g.step();
      ++strong.steps;
      if ((k + 1) % sp_.check_every == 0) check(g, kStrongBonds, strong.steps, 0);
    }
    g.set_contact_law(relax_law);
    for (auto& w : g.walls)
      w.kn = kn;
    g.init();
    const double d = gs.ball_diameter;
    cycle(g, kStrongBonds, d, kn, strong, [&](const Measures& m) { return at_rest(m, strong); });
    g.set_drag(0);
    strong.bonds_broken = long(g.bonds.size() - g.bonds.n_intact());
    strong.seconds = seconds_since(t0);
    out_.stages.push_back(strong);

    // 4. Strengths to their values, the grains' own contact law; servo walls to the initial
    //    stress, or with initial_stress 0 the walls left fixed at the e0 box (the paper's
    //    sample: e = e0, no initial stress; it may be loose in its box, as the paper's 1D
    //    sample carried no force before about 15 % strain, seed paper section 4).
    t0 = Clock::now();
    StageReport stress{"initial_stress"};
    const long broken0 = strong.bonds_broken;
    g.set_bond_strengths(out_.normal_strength, out_.shear_strength);
    if (!friction_control) {
      settle(g, friction_of(mat.contact), stress);
    } else {
      stress = compaction_search(g, broken0);
    }
    stress.bonds_broken = long(g.bonds.size() - g.bonds.n_intact()) - broken0;
    stress.seconds = seconds_since(t0);
    out_.stages.push_back(stress);
    out_.contacts = count_contacts(g);
    // The box of the open axes follows the walls (informative: snapshots print it).
    for (int a = 0; a < 3; ++a) {
      g.box.lo[a] = g.walls[std::size_t(2 * a)].point[a];
      g.box.hi[a] = g.walls[std::size_t(2 * a + 1)].point[a];
    }
  }

private:
  const PrepareSetup& su_;
  const SampleSpec& sp_;
  PreparedSample& out_;
  const PrepareProgress& progress_;
  const CompactionProgress& on_evaluation_;
  PrepareHistory* hist_; ///< where check() writes: the sample's, or an evaluation's

  /// The free normal and shear stiffness of the grains' balls (contact_law.hpp; linear: kn,
  /// ks): the walls' stiffnesses and the rest criterion's force scale.
  double ball_kn() const {
    return free_stiffness(su_.grain.material.contact, 0.5 * su_.grain.ball_diameter);
  }
  double ball_ks() const {
    return free_shear_stiffness(su_.grain.material.contact, 0.5 * su_.grain.ball_diameter);
  }

  /// Stage 4 at ball friction `friction`: the grains' contact law with it, the walls servo-
  /// controlled to the initial stress (or fixed with initial_stress 0), cycled until every wall
  /// is within stress_tolerance of the target and the sample is at rest.
  void settle(System& g, double friction, StageReport& rep) {
    const GrainMaterial& mat = su_.grain.material;
    g.set_contact_law(with_friction(mat.contact, friction));
    const bool servo = sp_.initial_stress > 0;
    const double ks = ball_ks();
    for (auto& w : g.walls) {
      w.ks = ks;
      w.friction = sp_.wall_friction;
      w.servo = servo;
      w.target = sp_.initial_stress;
      w.alpha = sp_.servo_alpha;
      w.v_max = sp_.servo_velocity;
      w.velocity = {};
    }
    update_wall_areas(g);
    g.init();
    cycle_at_stress(g, rep);
  }

  void cycle_at_stress(System& g, StageReport& rep) {
    const bool servo = sp_.initial_stress > 0;
    cycle(g, kInitialStress, su_.grain.ball_diameter, ball_kn(), rep, [&](const Measures& m) {
      if (servo) {
        for (const auto& ws : g.wall_states())
          if (std::abs(ws.stress - sp_.initial_stress) > sp_.stress_tolerance * sp_.initial_stress)
            return false;
        if (m.n_contacts == 0) return false;
      }
      return at_rest(m, rep);
    });
  }

  /// The grains' own friction back on a sample compacted at another: the contact law changed in
  /// place, so that the contacts keep their shear springs (init() would drop them, and with them
  /// the tangential forces that hold the packing), and the time step set as the automatic step
  /// sets it (dt_safety x critical), since the critical step falls where the tangential
  /// stiffness comes on (mu_c = 0 runs without it); then a new equilibrium at the stress.
  void restore_friction(System& s, StageReport& rep) {
    s.set_contact_law(su_.grain.material.contact);
    s.set_time_step(sp_.dt_safety * s.critical_time_step());
    rep.converged = false;
    cycle_at_stress(s, rep);
  }

  /// The start of every compaction (e_control friction): the stage-3 state with the box scaled
  /// by `s` about its centre and each grain translated with it, rigidly (its balls by the same
  /// (s - 1) (c_grain - c_box), c_grain the mean of its ball centres), so that the bonds keep
  /// their state and every contact between grains and with a wall opens (touching grains move
  /// apart by about (s - 1) D), at rest (velocities zeroed). From the e0 box a compaction ends
  /// below e0; from this box the loosest e is below (1 + e0) s^3 - 1 (with s^3 the
  /// compaction_dilation) instead, so that e0 lies inside the range of e(mu_c). The state of
  /// the e0 box (stages 1-3) is the one every mode shares.
  static System dilated(const System& g, double s) {
    System out = g;
    Vec3 c;
    for (int a = 0; a < 3; ++a)
      c[a] =
          0.5 * (g.walls[std::size_t(2 * a)].point[a] + g.walls[std::size_t(2 * a + 1)].point[a]);
    std::size_t n_grains = 0;
    for (std::int32_t k : g.balls.grain)
      n_grains = std::max(n_grains, std::size_t(k) + 1);
    std::vector<Vec3> centroid(n_grains, Vec3{});
    std::vector<double> count(n_grains, 0.0);
    for (std::size_t b = 0; b < g.balls.size(); ++b) {
      centroid[std::size_t(g.balls.grain[b])] += g.balls.x[b];
      count[std::size_t(g.balls.grain[b])] += 1;
    }
    for (std::size_t k = 0; k < n_grains; ++k)
      centroid[k] = centroid[k] * (1.0 / count[k]);
    for (std::size_t b = 0; b < out.balls.size(); ++b) {
      out.balls.x[b] += (centroid[std::size_t(g.balls.grain[b])] - c) * (s - 1.0);
      out.balls.v[b] = {};
      out.balls.w[b] = {};
    }
    for (auto& w : out.walls)
      for (int a = 0; a < 3; ++a)
        if (w.normal[a] != 0) w.point[a] = c[a] + s * (w.point[a] - c[a]);
    for (int a = 0; a < 3; ++a) {
      out.box.lo[a] = c[a] + s * (g.box.lo[a] - c[a]);
      out.box.hi[a] = c[a] + s * (g.box.hi[a] - c[a]);
    }
    return out;
  }

  /// Stage 4 with e_control friction (sample_e_control.hpp): each evaluation compacts a copy of
  /// the stage-3 state `g` at mu_c, restores the grains' friction and re-equilibrates; the
  /// evaluation closest to e0 becomes `g` and its history the sample's. The report is the kept
  /// evaluation's end state, with the steps of all evaluations (what the stage cost).
  StageReport compaction_search(System& g, long broken0) {
    const double s_edge = std::cbrt(sp_.compaction_dilation);
    const System start = dilated(g, s_edge);
    out_.edge_start = s_edge * out_.edge0;
    const PrepareHistory history0 = out_.history;
    const double mu_grain = friction_of(su_.grain.material.contact);
    System kept;
    PrepareHistory kept_history;
    StageReport kept_report;
    double kept_gap = 0;
    long total_steps = 0;
    const auto evaluate = [&](double mu) {
      const auto t0 = Clock::now();
      System s = start;
      PrepareHistory h = history0;
      hist_ = &h;
      StageReport rep{"initial_stress"};
      CompactionEvaluation ev;
      ev.friction = mu;
      settle(s, mu, rep);
      ev.e_compaction = void_ratio(s);
      bool converged = rep.converged;
      if (mu != mu_grain) {
        restore_friction(s, rep);
        converged = converged && rep.converged;
      }
      hist_ = &out_.history;
      rep.converged = converged;
      ev.e = void_ratio(s);
      ev.steps = rep.steps;
      ev.converged = converged;
      ev.bonds_broken = long(s.bonds.size() - s.bonds.n_intact()) - broken0;
      ev.seconds = seconds_since(t0);
      total_steps += rep.steps;
      // The same rule as the search's best: strictly closer, the first of equals.
      const double gap = std::abs(ev.e - sp_.e0);
      if (kept_history.stage.empty() || gap < kept_gap) {
        kept = std::move(s);
        kept_history = std::move(h);
        kept_report = rep;
        kept_gap = gap;
      }
      if (on_evaluation_) on_evaluation_(ev);
      return ev;
    };
    CompactionSearch search = search_compaction_friction(
        sp_.e0, sp_.e_tolerance, sp_.compaction_friction_max, sp_.compaction_evaluations, evaluate);
    if (!search.reachable) unreachable(search);
    g = std::move(kept);
    out_.history = std::move(kept_history);
    out_.compaction = std::move(search);
    kept_report.steps = total_steps;
    return kept_report;
  }

  /// e0 outside what the bracket's ends reach: an input error at sample.e0 with both ends and
  /// what to change.
  [[noreturn]] void unreachable(const CompactionSearch& search) const {
    const double e_hi = search.evaluations.at(0).e, e_lo = search.evaluations.at(1).e;
    const bool loose = sp_.e0 > std::max(e_hi, e_lo);
    const std::string problem = fmt::format(
        "not reachable at initial_stress {:g} Pa by the compaction friction: compacted from the "
        "start box of e = {:.4f} (compaction_dilation {:g}), the sample ends at e = {:.4f} with "
        "friction 0 and e = {:.4f} with compaction_friction_max = {:g} (after the grains' "
        "friction {:g} is restored; e_tolerance {:g})",
        sp_.initial_stress, (1.0 + sp_.e0) * sp_.compaction_dilation - 1.0, sp_.compaction_dilation,
        e_lo, e_hi, sp_.compaction_friction_max, friction_of(su_.grain.material.contact),
        sp_.e_tolerance);
    const CompactionEvaluation& top = search.evaluations.at(0);
    const std::string change =
        loose ? fmt::format("e0 <= {:.4f} here. A looser sample at this stress needs grains that "
                            "hold a looser packing with their own friction (grain.friction, "
                            "grains of more balls): a compaction friction above it leaves a "
                            "packing that compacts when the friction is restored (here at "
                            "compaction friction {:g}: e {:.4f} compacted, {:.4f} restored); "
                            "initial_stress 0 keeps the e0 box (e = e0 exactly)",
                            std::max(e_hi, e_lo) + sp_.e_tolerance, top.friction, top.e_compaction,
                            top.e)
              : fmt::format("e0 >= {:.4f} here: frictionless compaction is the densest this "
                            "control makes; initial_stress 0 keeps the e0 box (e = e0 exactly) "
                            "and a laboratory stage can load it",
                            std::min(e_hi, e_lo) - sp_.e_tolerance);
    if (su_.values.size() == 3) su_.values[2].require(false, "e0", problem, change);
    throw InputError({}, "sample.e0", fmt::format("{:g}", sp_.e0), problem, change);
  }

  static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }
};

} // namespace

PreparedSample prepare_sample(const PrepareSetup& setup, const PrepareProgress& progress,
                              const CompactionProgress& on_evaluation) {
  PreparedSample out;
  Stages(setup, out, progress, on_evaluation).run();
  return out;
}

} // namespace clastic::dem
