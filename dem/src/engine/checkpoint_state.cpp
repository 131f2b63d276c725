// The complete dynamic state of a System and of its neighbour search, for checkpoints.
//
// Exact restart (issue 3 item 7) needs every member that a later step reads, not only the
// positions and velocities: the forces of the last pass (the first half kick of velocity
// Verlet uses them), the pair list and the neighbour search's build-time positions (a rebuild
// at another step would re-evaluate the automatic time step and the wall candidates at another
// moment), contact and wall shear histories, bonds with their shear history and alive flags,
// shear-broken bonds waiting to become contacts, walls with their servo state, the cell and its
// servo, the energy ledger and the break events. Scratch arrays rebuilt before use (cell bins,
// per-ball dissipation, old pair lists) are left out.
#include "clastic/dem/engine/checkpoint_io.hpp"
#include "clastic/dem/engine/system.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

namespace clastic::dem {

namespace {

void put_particles(StateWriter& o, const Particles& p) {
  o.put(p.x), o.put(p.v), o.put(p.w), o.put(p.f), o.put(p.t), o.put(p.r), o.put(p.m);
  o.put(p.inv_m), o.put(p.inv_i), o.put(p.id), o.put(p.grain);
}
void get_particles(StateReader& in, Particles& p) {
  in.get(p.x), in.get(p.v), in.get(p.w), in.get(p.f), in.get(p.t), in.get(p.r), in.get(p.m);
  in.get(p.inv_m), in.get(p.inv_i), in.get(p.id), in.get(p.grain);
}
void put_bonds(StateWriter& o, const BondList& b) {
  o.put(b.i), o.put(b.j), o.put(b.d0), o.put(b.kn), o.put(b.ks), o.put(b.normal_strength);
  o.put(b.shear_strength), o.put(b.us), o.put(b.alive), o.put(b.grain);
}
void get_bonds(StateReader& in, BondList& b) {
  in.get(b.i), in.get(b.j), in.get(b.d0), in.get(b.kn), in.get(b.ks), in.get(b.normal_strength);
  in.get(b.shear_strength), in.get(b.us), in.get(b.alive), in.get(b.grain);
}
void put_pairs(StateWriter& o, const PairList& p) {
  o.put(p.i), o.put(p.j), o.put(p.image), o.put(p.first);
}
void get_pairs(StateReader& in, PairList& p) {
  in.get(p.i), in.get(p.j), in.get(p.image), in.get(p.first);
}

} // namespace

void NeighborSearch::save_state(StateWriter& o) const {
  o.put(skin_), o.put(rc_max_), o.put(n_builds_), o.put(x0_), o.put(l0_), o.put(periodic_);
  o.put(nc_);
}

void NeighborSearch::load_state(StateReader& in) {
  in.get(skin_), in.get(rc_max_), in.get(n_builds_), in.get(x0_), in.get(l0_), in.get(periodic_);
  in.get(nc_);
}

void System::save_state(StateWriter& o) const {
  put_particles(o, balls);
  o.put(box);
  put_bonds(o, bonds);
  o.put(walls);
  // The contact law: its index in ContactLaw (contact_law.hpp), then its parameters.
  o.put(std::uint32_t(law_.index()));
  std::visit([&o](const auto& l) { o.put(l); }, law_);
  o.put(fx_), o.put(dt_), o.put(step_), o.put(time_), o.put(gravity_);
  o.put(alpha_), o.put(box_velocity_), o.put(cell_servo_);
  ns_.save_state(o);
  put_pairs(o, pairs_);
  o.put(shifts_), o.put(shear_), o.put(slot_), o.put(meff_), o.put(ledger_);
  o.put(bond_first_), o.put(bond_of_ball_), o.put(bond_slot_), o.put(bond_broke_);
  o.put(pending_), o.put(events_), o.put(force_rebuild_), o.put(safety_), o.put(mass_phys_);
  o.put(wall_cand_), o.put(wall_shear_), o.put(wall_state_), o.put(wall_travel_);
}

void System::load_state(StateReader& in) {
  get_particles(in, balls);
  in.get(box);
  get_bonds(in, bonds);
  bond_added_.clear(); // the saved (sorted) order is the order added from here
  in.get(walls);
  std::uint32_t law_index = 0;
  in.get(law_index);
  if (law_index >= std::variant_size_v<ContactLaw>)
    throw IoError(fmt::format("contact law {} in the saved state: this build knows {} laws",
                              law_index, std::variant_size_v<ContactLaw>));
  law_ = contact_law_of_index(law_index);
  std::visit([&in](auto& l) { in.get(l); }, law_);
  in.get(fx_), in.get(dt_), in.get(step_), in.get(time_), in.get(gravity_);
  in.get(alpha_), in.get(box_velocity_), in.get(cell_servo_);
  ns_.load_state(in);
  get_pairs(in, pairs_);
  ++pairs_version_;
  in.get(shifts_), in.get(shear_), in.get(slot_), in.get(meff_), in.get(ledger_);
  in.get(bond_first_), in.get(bond_of_ball_), in.get(bond_slot_), in.get(bond_broke_);
  in.get(pending_), in.get(events_), in.get(force_rebuild_), in.get(safety_), in.get(mass_phys_);
  in.get(wall_cand_), in.get(wall_shear_), in.get(wall_state_), in.get(wall_travel_);
  // Scratch sized as the first step after init() finds it.
  wall_force_.clear();
  old_pairs_ = {};
  old_shear_.clear();
  if (fx_.energy) {
    const std::size_t n = balls.size();
    diss_fric_.assign(n, 0), diss_visc_.assign(n, 0), diss_damp_.assign(n, 0);
    work_body_.assign(n, 0);
  }
}

} // namespace clastic::dem
