// The DEM system: balls, box, contacts, and the time step loop.
//
// One step (velocity Verlet, as LAMMPS fix nve/sphere; with local damping it is PFC's central
// difference, since the two half kicks use the same damped force):
//   1. half kick and drift, per ball: v += dt/2 F/m, w += dt/2 T/I, x += dt v;
//   2. neighbour-list rebuild when a ball has moved half the skin (history carried over);
//   3. force pass, per ball i over its pairs (i, j > i): the contact kernel writes the force on i
//      into i's sum and the reaction on j into the pair's slot;
//   4. per ball: add the slots where it is the second member (in pair order), body forces and
//      local damping, then the second half kick;
//   5. box deformation (affine remap of positions; velocities are not remapped).
// Every ball sums its own interactions in a fixed order, so the result is bitwise the same for
// any number of OpenMP threads (no atomics, no reduction over floating point sums).
//
// Effects are compile-time switches of the passes: the pass is chosen once per step from the
// enabled set (effects.hpp), so a disabled effect has no branch in the per-contact loop.
#pragma once

#include "clastic/dem/engine/bonds.hpp"
#include "clastic/dem/engine/box.hpp"
#include "clastic/dem/engine/contact_law.hpp"
#include "clastic/dem/engine/neighbor.hpp"
#include "clastic/dem/engine/particles.hpp"
#include "clastic/dem/engine/walls.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace clastic::dem {

class StateWriter;
class StateReader;

/// Which effects run. A disabled effect costs nothing in the step loop.
struct Effects {
  bool contact = true;     ///< contact law (contact_law.hpp; the law is System::contact_law())
  bool viscous = false;    ///< the law's dashpots (linear gamma_n, gamma_t; Hertz restitution < 1)
  bool tangential = false; ///< tangential spring with Coulomb friction (mu > 0)
  bool gravity = false;    ///< body force m g
  bool local_damping = false;   ///< PFC local damping F (1 - alpha sgn(F v)) per component
  bool energy = false;          ///< accumulate friction and damping dissipation every step
  bool bonds = false;           ///< PFC contact bonds (set when the bond list is not empty)
  bool walls = false;           ///< planar walls (set when there are walls)
  bool auto_dt = false;         ///< time step = safety x critical, re-evaluated at rebuilds
  bool density_scaling = false; ///< inertial masses scaled so that the critical step is dt
};

/// Energy dissipated and work done, accumulated every step when Effects::energy is on [J].
struct EnergyLedger {
  double friction = 0;      ///< sliding friction
  double viscous = 0;       ///< viscous contact dashpots
  double local_damping = 0; ///< local non-viscous damping
  double body_work = 0;     ///< work of gravity
  double boundary_work = 0; ///< work of the deforming periodic cell and walls
};

class System {
public:
  Particles balls;
  Box box;
  BondList bonds;          ///< set before init(); sorted by (i, j) there
  std::vector<Wall> walls; ///< set before init(); their positions and velocities evolve

  /// The contact law of every ball pair (contact_law.hpp); walls take its wall form.
  void set_contact_law(const ContactLaw& law);
  void set_contact_law(const LinearContact& law) { set_contact_law(ContactLaw(law)); }
  void set_time_step(double dt) { dt_ = dt; }
  void set_skin(double skin) { ns_.set_skin(skin); }
  void set_gravity(Vec3 g);
  void set_local_damping(double alpha);
  /// Background viscous drag of rate `rate` [1/s]: every ball feels -m rate v and -I rate w, so
  /// that a ball in flight, which no contact and no local damping slows, loses its kinetic
  /// energy as exp(-2 rate t). A protocol setting, not state: save_state does not store it (the
  /// preparation sets it for its relaxation stage and clears it; docs/soil-samples.md). Its
  /// dissipation joins the ledger's viscous entry. 0 (the default) costs one test per step.
  void set_drag(double rate);
  [[nodiscard]] double drag() const { return drag_; }
  void set_energy_tracking(bool on) { fx_.energy = on; }
  /// Below this many balls the loops run on one thread (thread start-up would dominate).
  /// Results do not depend on it.
  void set_min_parallel(std::size_t n) {
    min_parallel_ = n;
    ns_.set_min_parallel(n);
  }
  /// Each thread's contiguous range of balls in the ball loops (force pass, integration) moves
  /// at every neighbour rebuild toward equal measured force-pass times (on by default). The
  /// results do not depend on the ranges, only the speed does.
  void set_thread_balance(bool on) { balance_ = on; }
  /// Fix the ranges: thread t of split.size() - 1 owns balls [split[t], split[t + 1]),
  /// split[0] = 0, split.back() = the number of balls, non-decreasing (tests; stops balancing).
  void set_thread_split(std::vector<std::size_t> split);
  /// The ranges in use (empty before the first step).
  [[nodiscard]] const std::vector<std::size_t>& thread_split() const { return split_; }
  /// Stress control of periodic axis `axis`: the edge follows a servo on the Love-Weber normal
  /// stress, strain rate = alpha (sigma_aa - target) / (K_aa dt) (extension positive) with
  /// K_aa = sum kn d_a^4 / |d|^2 / V the cell's affine stiffness, capped at max_rate [1/s].
  void set_cell_stress_control(int axis, double target, double max_rate, double alpha = 0.5);
  /// Edge velocity of the periodic box per axis [m/s] (affine deformation, step 5).
  void set_box_velocity(Vec3 v) { box_velocity_ = v; }
  [[nodiscard]] Vec3 box_velocity() const { return box_velocity_; }

  /// A ball whose centre lies outside [lo, hi] on an open axis at a neighbour rebuild stops the
  /// run (NumericalError naming the step, the ball, its position and velocity; an escaping ball
  /// triggers a rebuild every half skin it travels); unbounded by default. Independently of it,
  /// a position, velocity or spin that is no longer finite stops the run in the step it
  /// happens, naming the step, the ball and the quantity.
  void set_escape_bounds(Vec3 lo, Vec3 hi) {
    escape_lo_ = lo;
    escape_hi_ = hi;
  }
  [[nodiscard]] std::pair<Vec3, Vec3> escape_bounds() const { return {escape_lo_, escape_hi_}; }
  /// Time step from the critical one: dt = safety * dt_crit, re-evaluated at every rebuild.
  void set_time_step_auto(double safety) {
    fx_.auto_dt = true;
    safety_ = safety;
  }
  /// Density scaling for quasi-static runs: each ball's inertial mass (and inertia) is raised
  /// so that its own critical step is dt / safety (PFC's scheme); reported by mass_scale().
  void set_density_scaling(double safety) {
    fx_.density_scaling = true;
    safety_ = safety;
  }
  /// Largest and mean ratio inertial / physical mass (1 without density scaling).
  [[nodiscard]] std::pair<double, double> mass_scale() const;
  /// Critical time step min_b sqrt(m_b / K_b) over translation and rotation, K_b the summed
  /// stiffness of the ball's contacts, bonds and walls per axis (as YADE's
  /// GlobalStiffnessTimeStepper), each contact's tangent stiffness at its overlap from the law;
  /// a ball without contacts counts one contact of the law's free_stiffness (linear: kn).
  [[nodiscard]] double critical_time_step() const;
  [[nodiscard]] const std::vector<WallState>& wall_states() const { return wall_state_; }
  /// Love-Weber sum of the wall contacts, Voigt xx yy zz yz xz xy [N m], compression positive:
  /// over touching (wall, ball) pairs of -(x_c - x_b) (x) F, F the wall's force on the ball (its
  /// last pass) and x_c the contact point on the wall plane. With it the Love-Weber sum over every
  /// contact of a walled sample equals the boundary's sum x_c (x) F in static equilibrium.
  [[nodiscard]] std::array<double, 6> wall_virial() const;

  /// Every bond's normal and shear strength [N], indexed in the order the bonds were added to
  /// `bonds` (init() sorts them by ball pair; this follows the sort). A protocol that changes
  /// strengths during a run (the preparation's stage 3 factor) goes through here, never by
  /// index into `bonds`. After load_state() the order added is the saved (sorted) order.
  /// Throws std::invalid_argument unless both lists hold one value per bond.
  void set_bond_strengths(const std::vector<double>& normal, const std::vector<double>& shear);

  /// First neighbour build and force evaluation; call after the balls and the box are set.
  void init();
  void step();
  void run(long n_steps) {
    for (long s = 0; s < n_steps; ++s)
      step();
  }
  /// Checkpoint: every member that the next step reads, bitwise (checkpoint_state.cpp); a
  /// System restored with load_state() continues exactly as the saved one would have.
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

  [[nodiscard]] const Effects& effects() const { return fx_; }
  [[nodiscard]] const ContactLaw& contact_law() const { return law_; }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] long step_count() const { return step_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] long n_rebuilds() const { return ns_.n_builds(); }
  /// Wall-clock seconds of each pass of step(), summed while pass timing is on (off by
  /// default; `clastic bench dem` and `dem-bonded` print them per contact and per bond,
  /// docs/dem.md, "Cost per contact and per bond"). Each pass is timed on the calling thread around
  /// its parallel region (omp_get_wtime), so a pass's figure includes its barrier. `pair_steps` and
  /// `bond_steps` sum, over the timed steps, the listed pairs the contact pass visits and the
  /// bonds (intact or broken) the bond pass visits.
  struct PassTimes {
    double drift = 0, rebuild = 0, contacts = 0, walls = 0, bonds = 0, finish = 0, deform = 0;
    long steps = 0;
    double pair_steps = 0, bond_steps = 0;
    [[nodiscard]] double total() const {
      return drift + rebuild + contacts + walls + bonds + finish + deform;
    }
  };
  void set_pass_timing(bool on) { timing_ = on; }
  [[nodiscard]] const PassTimes& pass_times() const { return times_; }
  void reset_pass_times() { times_ = {}; }
  [[nodiscard]] const NeighborSearch& neighbor_search() const { return ns_; }
  [[nodiscard]] const PairList& pairs() const { return pairs_; }
  /// What each pair adds to its second member: force (minus the force on the first) and
  /// torque. One 48-byte slot per pair, so that the gather reads one cache line.
  struct Reaction {
    Vec3 f, t;
  };
  [[nodiscard]] const std::vector<Reaction>& pair_reaction() const { return slot_; }
  [[nodiscard]] const std::vector<Vec3>& shear_history() const { return shear_; }
  [[nodiscard]] const EnergyLedger& energy() const { return ledger_; }
  /// Every bond break so far, in the order they happened (bond order within a step).
  [[nodiscard]] const std::vector<BreakEvent>& break_events() const { return events_; }
  /// Force on the first ball of each bond and n x F_s, from the last step.
  struct BondSlot {
    Vec3 f, nxft;
  };
  [[nodiscard]] const std::vector<BondSlot>& bond_forces() const { return bond_slot_; }
  [[nodiscard]] Vec3 image_shift(std::uint8_t code) const { return shifts_.s[code]; }
  /// Separation x_i - x_j of pair q, image included.
  [[nodiscard]] Vec3 pair_separation(std::size_t q) const {
    return balls.x[pairs_.i[q]] - balls.x[pairs_.j[q]] + shifts_.s[pairs_.image[q]];
  }

private:
  ContactLaw law_;
  Effects fx_;
  Vec3 escape_lo_{-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                  -std::numeric_limits<double>::max()};
  Vec3 escape_hi_{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  [[nodiscard]] bool runaway() const; // any ball out of the escape bounds or not finite
  void check_runaway() const;         // throws naming the first such ball, if any
  double dt_ = 0;
  long step_ = 0;
  double time_ = 0;
  Vec3 gravity_{};
  double alpha_ = 0.7;
  double drag_ = 0; // background drag rate [1/s] (set_drag; not saved)
  Vec3 box_velocity_{};
  struct CellServo {
    bool on = false;
    double target = 0, max_rate = 0, alpha = 0.5;
  };
  std::array<CellServo, 3> cell_servo_{};
  void cell_virial(double vs[3], double k[3]) const;
  void cell_servo(const double vs[3], const double k[3]);
  NeighborSearch ns_;
  PairList pairs_;
  ImageShifts shifts_;
  std::vector<Vec3> shear_;
  std::vector<Reaction> slot_;
  std::vector<double> meff_;
  // Per-ball dissipation scratch (summed in ball order: deterministic).
  std::vector<double> diss_fric_, diss_visc_, diss_damp_, work_body_;
  std::size_t min_parallel_ = 2048;
  EnergyLedger ledger_;
  PairList old_pairs_;
  std::vector<Vec3> old_shear_;

  // Bonds: per-ball list of (bond << 1 | second-member flag), in bond order.
  std::vector<std::uint32_t> bond_first_, bond_of_ball_;
  std::vector<std::uint32_t> bond_added_; // for each bond, its index in the order added
  std::vector<BondSlot> bond_slot_;
  std::vector<std::int8_t> bond_broke_;
  struct Pending {
    std::uint32_t i, j;
    Vec3 shear;
  };
  std::vector<Pending> pending_; // shear-broken bonds in compression: become contacts
  // Bonds broken in this step's bond pass: inserted into the pair list at once (no rebuild).
  std::vector<AddedPair> added_;
  std::vector<Vec3> added_shear_;
  void insert_broken_pairs();
  std::vector<BreakEvent> events_;
  bool force_rebuild_ = false;
  double safety_ = 0.8;
  std::vector<double> mass_phys_; // physical masses under density scaling
  // Walls: candidate balls within reach at the last rebuild, with shear history.
  std::vector<std::vector<std::uint32_t>> wall_cand_;
  std::vector<std::vector<Vec3>> wall_shear_;
  std::vector<WallState> wall_state_;
  std::vector<double> wall_travel_;
  std::vector<Vec3> wall_force_;

  void validate() const;
  void stiffness(std::vector<Vec3>& kt, std::vector<Vec3>& kr) const;
  void update_time_step();
  void wall_candidates();
  void wall_pass();
  template <class L> void wall_pass_law(const L& law);
  void move_walls();

  void setup_bonds();
  [[nodiscard]] bool bonded(std::uint32_t i, std::uint32_t j) const;
  template <class L, bool V> void bond_pass();
  void rebuild();
  void forces();
  // Cross pairs (see the force passes in system.cpp): pairs whose second member lies in a
  // later thread's range. All threads evaluate them together before the pass's barrier; the
  // owner of the first member adds the force after that ball's other pairs, the owner of the
  // second starts its sums with the reaction. The plan is made once per pair list and team.
  struct CrossContact {
    std::uint32_t i = 0;     // first member
    std::uint32_t touch = 0; // 1 when the pair touched this step (f, nxft, slip, visc valid)
    Vec3 f, nxft;
    double slip = 0, visc = 0;
  };
  struct CrossPlan {
    long version = -1;              // pairs_version_ it was made for
    long split_version = -1;        // split_version_ it was made for
    int nt = 0;                     // team size it was made for
    std::vector<std::uint32_t> q;   // the cross pairs, ascending
    std::vector<std::uint32_t> own; // nt + 1: thread t's first members: q[own[t]..own[t+1])
    std::vector<std::uint32_t> in,
        in_start;                  // entries of q by thread of the second member, by (j, q)
    std::vector<CrossContact> out; // per entry of q: this step's result
  };
  CrossPlan cross_;
  long pairs_version_ = 0; // advanced whenever pairs_ changes
  // Thread ranges of the ball loops (see set_thread_balance): thread t of split_.size() - 1
  // owns [split_[t], split_[t + 1]); busy_ holds each thread's seconds in its own pairs since
  // the last move (one cache line per thread).
  std::vector<std::size_t> split_;
  std::vector<double> busy_;
  long split_version_ = 0;
  bool balance_ = true;
  static constexpr std::size_t kBusyStride = 8;
  bool timing_ = false; // pass timing (set_pass_timing): not part of the state
  PassTimes times_;
  void ball_range(int nt, int tid, std::size_t& lo, std::size_t& hi) const;
  void prepare_split(int nt);
  void rebalance();
  void add_busy(double since);
  void make_cross_plan(int nt);
  [[nodiscard]] bool cross_plan_current() const;
  // What a contact evaluation reads: ball positions, velocities, spins, radii; each pair's
  // second member and image; the image shifts.
  struct PairInputs {
    const Vec3 *x, *v, *w;
    const double* r;
    const std::uint32_t* pj;
    const std::uint8_t* img;
    const Vec3* shift;
  };
  [[nodiscard]] PairInputs pair_inputs() const;
  template <class L, bool V, bool T, bool E> void cross_pairs(std::size_t a, std::size_t b);
  template <class L, bool V, bool T> void cross_pairs_batch(std::size_t a, std::size_t b);
  void start_sums(std::size_t lo, std::size_t hi, int tid);
  template <class L, bool V, bool T, bool E>
  std::size_t open_range(bool plan_ok, int plan_nt, std::size_t& lo, std::size_t& hi,
                         std::size_t& ce);
  template <class L, bool V, bool T, bool E> void force_pass();
  template <class L, bool V, bool T> void contact_pass();
  template <bool G, bool D, bool E, bool B> void finish_pass(double kick);
  void finish(double kick);
  void deform();
};

} // namespace clastic::dem
