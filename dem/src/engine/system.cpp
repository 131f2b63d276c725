#include "clastic/dem/engine/system.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/engine/dispatch.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <stdexcept>

#include <algorithm>
#include <bit>
#include <cmath>

namespace clastic::dem {

void System::set_contact_law(const ContactLaw& law) {
  std::visit(
      [this](const auto& l) {
        if (const std::string p = l.problem(); !p.empty()) throw NumericalError(p);
        fx_.tangential = l.tangential();
        fx_.viscous = l.viscous();
      },
      law);
  law_ = law;
  fx_.contact = true;
}

void System::set_gravity(Vec3 g) {
  gravity_ = g;
  fx_.gravity = !(g == Vec3{});
}

void System::set_drag(double rate) {
  if (!(rate >= 0) || !std::isfinite(rate))
    throw NumericalError(fmt::format("drag rate {} 1/s: must be finite and >= 0", rate));
  drag_ = rate;
}

void System::set_local_damping(double alpha) {
  alpha_ = alpha;
  fx_.local_damping = alpha > 0;
}

void System::init() {
  validate();
  shifts_.update(box.length());
  wall_travel_.assign(walls.size(), 0.0);
  wall_cand_.clear();
  wall_shear_.clear();
  pairs_ = {};
  ++pairs_version_;
  setup_bonds();
  rebuild();
  forces();
  finish(0.0);
}

void System::rebuild() {
  const bool par = balls.size() >= min_parallel_;
  // Before binning: a ball beyond the escape bounds or a state no longer finite stops the run
  // naming them (and keeps the grid bounded by the domain).
  if (runaway()) check_runaway();
  rebalance();
  // Carry contact history over: old and new lists are both sorted by (i, j).
  std::swap(old_pairs_, pairs_);
  std::swap(old_shear_, shear_);
  ++pairs_version_;
  if (fx_.bonds)
    ns_.build(balls, box, pairs_,
              [this](std::uint32_t i, std::uint32_t j) { return bonded(i, j); });
  else
    ns_.build(balls, box, pairs_);
  const std::size_t n = balls.size(), np = pairs_.size();
  reserve_growing(shear_, np), reserve_growing(slot_, np), reserve_growing(meff_, np);
  shear_.assign(np, Vec3{});
  slot_.assign(np, Reaction{});
  meff_.resize(np);
  const bool carry = fx_.tangential && old_pairs_.first.size() == n + 1;
#pragma omp parallel for schedule(static) if (par)
  for (std::size_t b = 0; b < n; ++b) {
    for (std::uint32_t q = pairs_.first[b]; q < pairs_.first[b + 1]; ++q) {
      const std::uint32_t j = pairs_.j[q];
      meff_[q] = 1.0 / (balls.inv_m[b] + balls.inv_m[j]);
    }
    if (!carry) continue;
    std::uint32_t o = old_pairs_.first[b];
    const std::uint32_t oe = old_pairs_.first[b + 1];
    for (std::uint32_t q = pairs_.first[b]; q < pairs_.first[b + 1] && o < oe; ++q) {
      while (o < oe && old_pairs_.j[o] < pairs_.j[q])
        ++o;
      if (o < oe && old_pairs_.j[o] == pairs_.j[q]) shear_[q] = old_shear_[o];
    }
  }
  // Bonds broken in shear while compressed go on as contacts with their shear history.
  for (const auto& pd : pending_)
    for (std::uint32_t q = pairs_.first[pd.i]; q < pairs_.first[pd.i + 1]; ++q)
      if (pairs_.j[q] == pd.j) shear_[q] = pd.shear;
  pending_.clear();
  force_rebuild_ = false;
  shifts_.update(box.length());
  if (!walls.empty() || fx_.walls) wall_candidates();
  if (fx_.auto_dt || fx_.density_scaling) update_time_step();
}

void System::set_bond_strengths(const std::vector<double>& normal,
                                const std::vector<double>& shear) {
  const std::size_t nb = bonds.size();
  if (normal.size() != nb || shear.size() != nb)
    throw std::invalid_argument(fmt::format("set_bond_strengths: {} normal and {} shear "
                                            "strengths for {} bonds",
                                            normal.size(), shear.size(), nb));
  if (bond_added_.size() > nb) bond_added_.clear();
  for (std::size_t k = bond_added_.size(); k < nb; ++k)
    bond_added_.push_back(std::uint32_t(k));
  for (std::size_t k = 0; k < nb; ++k) {
    bonds.normal_strength[k] = normal[bond_added_[k]];
    bonds.shear_strength[k] = shear[bond_added_[k]];
  }
}

void System::setup_bonds() {
  const std::size_t nb = bonds.size(), n = balls.size();
  fx_.bonds = nb > 0;
  if (!fx_.bonds) return;
  for (std::size_t k = 0; k < nb; ++k)
    if (bonds.j[k] >= n || bonds.i[k] == bonds.j[k])
      throw NumericalError(fmt::format("bond {} joins balls {} and {}: not two distinct balls of "
                                       "the {} in the system",
                                       k, bonds.i[k], bonds.j[k], n));
  // Sort by (i, j): the order of the per-ball sums and of the break events.
  std::vector<std::size_t> order(nb);
  for (std::size_t k = 0; k < nb; ++k)
    order[k] = k;
  std::stable_sort(order.begin(), order.end(), [this](std::size_t a, std::size_t b) {
    return bonds.i[a] != bonds.i[b] ? bonds.i[a] < bonds.i[b] : bonds.j[a] < bonds.j[b];
  });
  if (bond_added_.size() > nb) bond_added_.clear(); // bonds replaced: their order as given
  for (std::size_t k = bond_added_.size(); k < nb; ++k)
    bond_added_.push_back(std::uint32_t(k));
  std::vector<std::uint32_t> added(nb);
  for (std::size_t k = 0; k < nb; ++k)
    added[k] = bond_added_[order[k]];
  bond_added_ = std::move(added);
  BondList sorted;
  for (std::size_t k : order) {
    sorted.add(bonds.i[k], bonds.j[k], bonds.d0[k], bonds.kn[k], bonds.ks[k],
               bonds.normal_strength[k], bonds.shear_strength[k], bonds.grain[k]);
    sorted.us.back() = bonds.us[k];
    sorted.alive.back() = bonds.alive[k];
  }
  bonds = std::move(sorted);
  bond_first_.assign(n + 1, 0);
  for (std::size_t k = 0; k < nb; ++k) {
    ++bond_first_[bonds.i[k] + 1];
    ++bond_first_[bonds.j[k] + 1];
  }
  for (std::size_t b = 0; b < n; ++b)
    bond_first_[b + 1] += bond_first_[b];
  bond_of_ball_.assign(2 * nb, 0);
  std::vector<std::uint32_t> fill(n, 0);
  for (std::size_t k = 0; k < nb; ++k) {
    const auto a = bonds.i[k], b = bonds.j[k];
    bond_of_ball_[bond_first_[a] + fill[a]++] = std::uint32_t(k << 1);
    bond_of_ball_[bond_first_[b] + fill[b]++] = std::uint32_t((k << 1) | 1u);
  }
  bond_slot_.assign(nb, BondSlot{});
  bond_broke_.assign(nb, -1);
}

bool System::bonded(std::uint32_t i, std::uint32_t j) const {
  for (std::uint32_t k = bond_first_[i]; k < bond_first_[i + 1]; ++k) {
    const std::uint32_t e = bond_of_ball_[k];
    if ((e & 1u) == 0 && bonds.j[e >> 1] == j) return bonds.alive[e >> 1] != 0;
  }
  return false;
}

template <class L, bool V> void System::bond_pass() {
  const std::size_t nb = bonds.size();
  const bool par = nb >= min_parallel_;
  const Vec3* x = balls.x.data();
  const Vec3* v = balls.v.data();
  const Vec3* w = balls.w.data();
  const double* r = balls.r.data();
  const double* inv_m = balls.inv_m.data();
  const L law = std::get<L>(law_);
  const double dt = dt_;
  const Vec3 len = box.length();
#pragma omp parallel for schedule(static) if (par)
  for (std::size_t k = 0; k < nb; ++k) {
    bond_broke_[k] = -1;
    if (!bonds.alive[k]) {
      bond_slot_[k] = {};
      continue;
    }
    const std::uint32_t i = bonds.i[k], j = bonds.j[k];
    Vec3 d = x[i] - x[j];
    // A bond never spans half a periodic box: take the nearest image.
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) d[a] -= len[a] * std::nearbyint(d[a] / len[a]);
    BondForce bf = contact_bond(bonds.kn[k], bonds.ks[k], bonds.d0[k], bonds.normal_strength[k],
                                bonds.shear_strength[k], d, r[i], r[j], v[i], v[j], w[i], w[j], dt,
                                bonds.us[k]);
    if constexpr (V) {
      // The contact's dashpots act on bonded pairs too (PFC applies viscous damping at every
      // contact, bonded or not).
      const double meff = 1.0 / (inv_m[i] + inv_m[j]);
      const Vec3 n = d * (1.0 / norm(d));
      const Vec3 vr = v[i] - v[j];
      const double vn = dot(vr, n);
      const Vec3 vt = tangential_velocity(vr, vn, n, r[i] * w[i] + r[j] * w[j]);
      const Vec3 fd = law.bond_dashpot(meff, vn, n, vt);
      bf.f += fd;
      bf.nxft += cross(n, fd);
    }
    if (bf.broken >= 0) {
      bond_broke_[k] = std::int8_t(bf.broken);
      bonds.alive[k] = 0;
      bond_slot_[k] = {};
      if (bf.broken == int(BreakMode::Shear) && bf.fn > 0 && fx_.contact) {
        // Goes on as a frictional contact: this step already at the Coulomb limit.
        const double lim = law.friction * bf.fn;
        const Vec3 n = d * (1.0 / norm(d));
        Vec3 ft = -bonds.ks[k] * bonds.us[k];
        if (bf.fs > lim) ft = (lim / bf.fs) * ft;
        bond_slot_[k].f = bf.fn * n + ft;
        bond_slot_[k].nxft = cross(n, ft);
      }
      continue;
    }
    bond_slot_[k].f = bf.f;
    bond_slot_[k].nxft = bf.nxft;
  }
  // Events in bond order (deterministic), and the hand-over to contacts.
  for (std::size_t k = 0; k < nb; ++k) {
    if (bond_broke_[k] < 0) continue;
    const std::uint32_t i = bonds.i[k], j = bonds.j[k];
    Vec3 d = x[i] - x[j];
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) d[a] -= len[a] * std::nearbyint(d[a] / len[a]);
    const Vec3 n = d * (1.0 / norm(d));
    const double fn = bonds.kn[k] * (bonds.d0[k] - norm(d));
    BreakEvent ev;
    ev.step = step_ + 1;
    ev.time = time_ + dt_;
    ev.ball_i = balls.id[i];
    ev.ball_j = balls.id[j];
    ev.grain = bonds.grain[k];
    ev.mode = BreakMode(bond_broke_[k]);
    ev.position = x[j] + (r[j] + 0.5 * (norm(d) - r[i] - r[j])) * n;
    ev.fn = fn;
    ev.fs = bonds.ks[k] * norm(bonds.us[k]);
    events_.push_back(ev);
    // From now on the pair is a contact candidate: it joins the pair list at once, through
    // its nearest image (valid until the next rebuild, as positions are wrapped only there).
    // Bonded pairs were left out of the list however close, so the pair may touch already;
    // one that has moved apart costs an overlap test until the next rebuild drops it.
    AddedPair ap{i, j, std::uint8_t(kNoImage)};
    int sgn[3] = {0, 0, 0};
    const Vec3 dij = x[i] - x[j];
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) sgn[a] = std::clamp(-int(std::nearbyint(dij[a] / len[a])), -1, 1);
    ap.image = std::uint8_t(image_code(sgn[0], sgn[1], sgn[2]));
    Vec3 us{};
    if (ev.mode == BreakMode::Shear && fn > 0 && fx_.contact) {
      // Contact history: the same shear force under the contact's stiffness, at most mu F_n.
      us = bonds.us[k];
      const double lim = law.friction * fn;
      if (ev.fs > lim && ev.fs > 0) us = (lim / ev.fs) * us;
      us = law.history_from_bond(us, bonds.ks[k], bonds.d0[k] - norm(d),
                                 r[i] * r[j] / (r[i] + r[j]));
    }
    added_.push_back(ap);
    added_shear_.push_back(us);
  }
  insert_broken_pairs();
}

// Breaks cost one merge of the sorted pair list (O(pairs), serial, so the same for any thread
// count) instead of a neighbour rebuild: the bonds are in (i, j) order, so added_ is too.
void System::insert_broken_pairs() {
  if (added_.empty()) return;
  const std::vector<std::uint32_t> from = insert_pairs(pairs_, balls.size(), added_);
  ++pairs_version_;
  const std::size_t np = pairs_.size();
  old_shear_.resize(np);
  std::vector<Reaction> slot(np);
  std::vector<double> meff(np);
  for (std::size_t q = 0; q < np; ++q) {
    const std::uint32_t o = from[q];
    if (o & kAddedPair) {
      const std::uint32_t k = o & ~kAddedPair;
      old_shear_[q] = added_shear_[k];
      slot[q] = Reaction{};
      meff[q] = 1.0 / (balls.inv_m[pairs_.i[q]] + balls.inv_m[pairs_.j[q]]);
    } else {
      old_shear_[q] = shear_[o];
      slot[q] = slot_[o];
      meff[q] = meff_[o];
    }
  }
  std::swap(shear_, old_shear_);
  slot_ = std::move(slot);
  meff_ = std::move(meff);
  added_.clear();
  added_shear_.clear();
}

// How the contact forces are summed (the same for both passes below, and for any number of
// threads). Every listed pair (i, j), i < j, adds its force to i and its reaction to j at once
// (Newton's third law, no second pass over the pairs), and each ball's force is the sum of its
// contributions in pair order starting from zero: first the reactions of the pairs where it is
// second member (their first members come before it), then its own pairs. One thread visiting
// the balls in order produces exactly this order. With several threads, each owning a
// contiguous range of balls [lo, hi), a pair whose second member lies beyond hi ("cross pair":
// few when the ball order is spatially coherent, many for a random order) is evaluated first,
// before a barrier, by all threads together (the list split evenly): its reaction goes to the
// pair's slot and its force on i is kept. After the barrier each thread starts its balls' sums
// with the reactions of the cross pairs reaching them from lower ranges (for each ball in pair
// order: the first of its pairs as second member), then runs its own pairs in order, adding a
// ball's kept cross-pair forces after its other pairs (they are its last pairs). So the sums
// are bitwise those of one thread.
namespace {
// The equal split of n balls over nt threads (libgomp's static schedule): the ranges until
// the first rebalance. Every ball loop of a step takes its range from System::ball_range, so
// that each ball's data stays in one core's cache.
inline void thread_range(std::size_t n, int nt, int t, std::size_t& lo, std::size_t& hi) {
  const std::size_t q = n / std::size_t(nt), rem = n % std::size_t(nt), k = std::size_t(t);
  lo = q * k + std::min(k, rem);
  hi = lo + q + (k < rem ? 1 : 0);
}

// End of ball i's pairs inside its thread's range [.., hi): its pairs are sorted by j, so those
// reaching beyond hi (cross pairs) are the tail [own_end, first[i + 1]).
inline std::uint32_t own_end(const std::uint32_t* first, const std::uint32_t* pj, std::size_t i,
                             std::size_t hi) {
  std::uint32_t q = first[i + 1];
  while (q > first[i] && pj[q - 1] >= hi)
    --q;
  return q;
}
} // namespace

void System::ball_range(int nt, int tid, std::size_t& lo, std::size_t& hi) const {
  if (split_.size() == std::size_t(nt) + 1 && split_.back() == balls.size()) {
    lo = split_[std::size_t(tid)];
    hi = split_[std::size_t(tid) + 1];
  } else {
    thread_range(balls.size(), nt, tid, lo, hi);
  }
}

// Inside a force pass's region: this thread's seconds in its own pairs since `since`.
void System::add_busy(double since) {
  const std::size_t t = std::size_t(omp_get_thread_num());
  if (busy_.size() == std::size_t(omp_get_num_threads()) * kBusyStride)
    busy_[t * kBusyStride] += omp_get_wtime() - since;
}

void System::set_thread_split(std::vector<std::size_t> split) {
  if (split.size() < 2 || split.front() != 0 || split.back() != balls.size() ||
      !std::is_sorted(split.begin(), split.end()))
    throw NumericalError(fmt::format(
        "thread split of {} entries (first {}, last {}): needs at least two, 0 first, the "
        "number of balls ({}) last, non-decreasing",
        split.size(), split.empty() ? 0 : split.front(), split.empty() ? 0 : split.back(),
        balls.size()));
  split_ = std::move(split);
  busy_.assign((split_.size() - 1) * kBusyStride, 0.0);
  balance_ = false;
  ++split_version_;
}

// Serial, before a step's loops: the equal split when the ranges are not for nt threads and
// the current number of balls.
void System::prepare_split(int nt) {
  const std::size_t n = balls.size();
  if (split_.size() == std::size_t(nt) + 1 && split_.back() == n) return;
  split_.assign(std::size_t(nt) + 1, 0);
  for (int t = 0; t < nt; ++t) {
    std::size_t lo, hi;
    thread_range(n, nt, t, lo, hi);
    split_[std::size_t(t) + 1] = hi;
  }
  busy_.assign(std::size_t(nt) * kBusyStride, 0.0);
  ++split_version_;
}

// Serial, at a neighbour rebuild: move the ranges halfway toward sizes that would have given
// equal times at each thread's measured cost per ball since the last move (a thread that is
// slower per ball, whatever the reason, gets fewer balls), by at most a sixteenth of an equal
// range per move (one interval disturbed by the machine moves them little). Below 1 %
// imbalance, or with too little measured, nothing moves.
void System::rebalance() {
  const std::size_t nt = split_.size() - 1, n = balls.size();
  if (!balance_ || split_.size() < 3 || split_.back() != n) return;
  double sum = 0, worst = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const double b = busy_[t * kBusyStride];
    if (!(b > 0) || split_[t + 1] == split_[t]) return;
    sum += b;
    worst = std::max(worst, b);
  }
  const double mean = sum / double(nt);
  if (sum < 1e-3 || worst < 1.01 * mean) return;
  std::vector<double> speed(nt); // balls per second of thread t
  double speed_sum = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    speed[t] = double(split_[t + 1] - split_[t]) / busy_[t * kBusyStride];
    speed_sum += speed[t];
  }
  const double least = double(n) / double(8 * nt); // no range shrinks below an eighth of equal
  const double most = double(n) / double(16 * nt); // nor moves more than a sixteenth at once
  std::vector<std::size_t> next(nt + 1, 0);
  double acc = 0;
  for (std::size_t t = 0; t + 1 < nt; ++t) {
    const double now = double(split_[t + 1] - split_[t]);
    const double want = double(n) * speed[t] / speed_sum;
    acc += std::max(least, now + std::clamp(0.5 * (want - now), -most, most));
    next[t + 1] = std::min(n, std::max(next[t], std::size_t(std::llround(acc))));
  }
  next[nt] = n;
  std::fill(busy_.begin(), busy_.end(), 0.0);
  if (next == split_) return;
  split_ = std::move(next);
  ++split_version_;
}

// Whether the plan was made for the current pair list and ranges (its team size is checked
// inside the region, where it is known).
bool System::cross_plan_current() const {
  return cross_.version == pairs_version_ && cross_.split_version == split_version_;
}

void System::make_cross_plan(int nt) {
  CrossPlan& c = cross_;
  c.version = pairs_version_;
  c.split_version = split_version_;
  c.nt = nt;
  c.q.clear();
  c.own.assign(std::size_t(nt) + 1, 0);
  c.in_start.assign(std::size_t(nt) + 1, 0);
  c.in.clear();
  if (nt > 1) {
    const std::uint32_t* first = pairs_.first.data();
    const std::uint32_t* pj = pairs_.j.data();
    std::vector<std::size_t> bound(std::size_t(nt) + 1, 0); // range t is [bound[t], bound[t+1])
    for (int t = 0; t < nt; ++t) {
      std::size_t lo, hi;
      ball_range(nt, t, lo, hi);
      bound[std::size_t(t) + 1] = hi;
      c.own[std::size_t(t)] = std::uint32_t(c.q.size());
      for (std::size_t i = lo; i < hi; ++i)
        for (std::uint32_t q = own_end(first, pj, i, hi); q < first[i + 1]; ++q)
          c.q.push_back(q);
    }
    c.own[std::size_t(nt)] = std::uint32_t(c.q.size());
    // Group by the thread owning the second member (counting sort, stable: ascending q), then
    // order each group by second member (stable: for one ball its pairs stay in pair order).
    // The range holding ball b: the last t with bound[t] <= b (empty ranges skipped).
    auto range_of = [&](std::size_t b) {
      return std::size_t(std::upper_bound(bound.begin(), bound.end(), b) - bound.begin()) - 1;
    };
    for (std::uint32_t q : c.q)
      ++c.in_start[range_of(pj[q]) + 1];
    for (int t = 0; t < nt; ++t)
      c.in_start[std::size_t(t) + 1] += c.in_start[std::size_t(t)];
    c.in.resize(c.q.size());
    std::vector<std::uint32_t> fill(c.in_start.begin(), c.in_start.end() - 1);
    for (std::uint32_t k = 0; k < c.q.size(); ++k)
      c.in[fill[range_of(pj[c.q[k]])]++] = k;
    for (int t = 0; t < nt; ++t)
      std::stable_sort(c.in.begin() + c.in_start[std::size_t(t)],
                       c.in.begin() + c.in_start[std::size_t(t) + 1],
                       [&](std::uint32_t a, std::uint32_t b) { return pj[c.q[a]] < pj[c.q[b]]; });
  }
  c.out.resize(c.q.size());
  for (std::size_t k = 0; k < c.q.size(); ++k)
    c.out[k].i = pairs_.i[c.q[k]];
}

System::PairInputs System::pair_inputs() const {
  return {balls.x.data(),  balls.v.data(),      balls.w.data(),  balls.r.data(),
          pairs_.j.data(), pairs_.image.data(), shifts_.s.data()};
}

// Cross pairs [a, b) of the plan with the scalar kernel (the pass with energy terms).
template <class L, bool V, bool T, bool E> void System::cross_pairs(std::size_t a, std::size_t b) {
  const auto [x, v, w, r, pj, img, shift] = pair_inputs();
  const L law = std::get<L>(law_);
  for (std::size_t k = a; k < b; ++k) {
    const std::uint32_t q = cross_.q[k];
    CrossContact& o = cross_.out[k];
    const std::uint32_t i = o.i, j = pj[q];
    const Vec3 d = x[i] - x[j] + shift[img[q]];
    ContactForce c;
    o.touch = law.template pair<V, T, E>(d, r[i], r[j], v[i], v[j], w[i], w[j], meff_[q], dt_,
                                         shear_[q], c)
                  ? 1u
                  : 0u;
    if (!o.touch) {
      slot_[q] = Reaction{};
      continue;
    }
    slot_[q].f = -c.f;
    slot_[q].t = T ? -r[j] * c.nxft : Vec3{};
    o.f = c.f;
    o.nxft = T ? c.nxft : Vec3{};
    o.slip = c.slip_work;
    o.visc = c.visc_work;
  }
}

// Cross pairs [a, b) of the plan in SIMD batches (the pass without energy terms): the same
// overlap test and kernel as contact_pass(), so bitwise the scalar results.
template <class L, bool V, bool T> void System::cross_pairs_batch(std::size_t a, std::size_t b) {
  const auto [x, v, w, r, pj, img, shift] = pair_inputs();
  const L law = std::get<L>(law_);
  const std::uint32_t* cq = cross_.q.data();
  CrossContact* out = cross_.out.data();
  ContactBatch bt;
  alignas(64) std::uint32_t bk[ContactBatch::kSize];
  for (std::size_t k0 = a; k0 < b;) {
    const std::size_t k1 = std::min(b, k0 + std::size_t(ContactBatch::kSize));
    int m = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      const std::uint32_t q = cq[k], i = out[k].i, j = pj[q];
      const Vec3 d = x[i] - x[j] + shift[img[q]];
      const double rs = r[i] + r[j];
      const bool touch = dot(d, d) < rs * rs;
      out[k].touch = touch ? 1u : 0u;
      slot_[q] = Reaction{};
      if constexpr (T)
        if (!touch) shear_[q] = Vec3{};
      bt.dx[m] = d.x, bt.dy[m] = d.y, bt.dz[m] = d.z, bt.rs[m] = rs;
      bk[m] = std::uint32_t(k);
      m += touch ? 1 : 0;
    }
    for (int e = 0; e < m; ++e) {
      const std::uint32_t q = cq[bk[e]], i = out[bk[e]].i, j = pj[q];
      const Vec3 vr = v[i] - v[j];
      bt.vx[e] = vr.x, bt.vy[e] = vr.y, bt.vz[e] = vr.z;
      bt.meff[e] = meff_[q];
      if constexpr (L::kReducedRadius) bt.rr[e] = r[i] * r[j] / (r[i] + r[j]);
      if constexpr (T) {
        const Vec3 ws = r[i] * w[i] + r[j] * w[j];
        bt.wx[e] = ws.x, bt.wy[e] = ws.y, bt.wz[e] = ws.z;
        const Vec3 u = shear_[q];
        bt.ux[e] = u.x, bt.uy[e] = u.y, bt.uz[e] = u.z;
      }
    }
    law.template batch<V, T>(dt_, m, bt);
    for (int e = 0; e < m; ++e) {
      const std::uint32_t q = cq[bk[e]], j = pj[q];
      CrossContact& o = out[bk[e]];
      o.f = {bt.fx[e], bt.fy[e], bt.fz[e]};
      slot_[q].f = -o.f;
      if constexpr (T) {
        o.nxft = {bt.tx[e], bt.ty[e], bt.tz[e]};
        slot_[q].t = -r[j] * o.nxft;
        shear_[q] = {bt.ux[e], bt.uy[e], bt.uz[e]};
      }
    }
    k0 = k1;
  }
}

// After the barrier: zero the range's sums and add the reactions of the cross pairs reaching
// it from lower ranges, each ball's in pair order.
void System::start_sums(std::size_t lo, std::size_t hi, int tid) {
  Vec3* f = balls.f.data();
  Vec3* t = balls.t.data();
  for (std::size_t b = lo; b < hi; ++b)
    f[b] = Vec3{}, t[b] = Vec3{};
  const std::uint32_t* pj = pairs_.j.data();
  for (std::uint32_t e = cross_.in_start[std::size_t(tid)];
       e < cross_.in_start[std::size_t(tid) + 1]; ++e) {
    const std::uint32_t k = cross_.in[e];
    if (!cross_.out[k].touch) continue;
    const std::uint32_t q = cross_.q[k], b = pj[q];
    f[b] += slot_[q].f;
    t[b] += slot_[q].t;
  }
}

// Inside a force pass's parallel region: this thread's range of balls [lo, hi), the plan made
// if the pair list or the team changed (plan_ok, plan_nt: read before the region, so that
// every thread takes the same branch), the cross pairs evaluated by all threads, a barrier,
// and this thread's sums started. Returns the start of this thread's kept cross-pair forces in
// cross_.out; ce is their end.
template <class L, bool V, bool T, bool E>
std::size_t System::open_range(bool plan_ok, int plan_nt, std::size_t& lo, std::size_t& hi,
                               std::size_t& ce) {
  const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
  ball_range(nt, tid, lo, hi);
  if (!plan_ok || plan_nt != nt) {
#pragma omp single
    make_cross_plan(nt);
  }
  if (nt > 1) {
    const std::size_t nc = cross_.q.size();
    const std::size_t a = nc * std::size_t(tid) / std::size_t(nt);
    const std::size_t b = nc * std::size_t(tid + 1) / std::size_t(nt);
    if constexpr (E)
      cross_pairs<L, V, T, E>(a, b);
    else
      cross_pairs_batch<L, V, T>(a, b);
#pragma omp barrier
  }
  start_sums(lo, hi, tid);
  ce = cross_.own[std::size_t(tid) + 1];
  return cross_.own[std::size_t(tid)];
}

template <class L, bool V, bool T, bool E> void System::force_pass() {
  const bool par = balls.size() >= min_parallel_;
  const Vec3* x = balls.x.data();
  const Vec3* v = balls.v.data();
  const Vec3* w = balls.w.data();
  const double* r = balls.r.data();
  Vec3* f = balls.f.data();
  Vec3* t = balls.t.data();
  const std::uint32_t* first = pairs_.first.data();
  const std::uint32_t* pj = pairs_.j.data();
  const std::uint8_t* img = pairs_.image.data();
  const double* meff = meff_.data();
  Vec3* shear = shear_.data();
  Reaction* slot = slot_.data();
  const Vec3* shift = shifts_.s.data();
  const L law = std::get<L>(law_);
  const double dt = dt_;
  double* dfric = E ? diss_fric_.data() : nullptr;
  double* dvisc = E ? diss_visc_.data() : nullptr;
  const bool plan_ok = cross_plan_current();
  const int plan_nt = cross_.nt;
#pragma omp parallel if (par)
  {
    std::size_t lo, hi, ce;
    std::size_t ck = open_range<L, V, T, E>(plan_ok, plan_nt, lo, hi, ce); // next kept cross force
    const CrossContact* cross = cross_.out.data();
    const double t_own = omp_get_wtime();
    // Indices of this ball's touching pairs: the overlap test runs branch-free over all listed
    // pairs first, so that the contact law loops over contacts only (no mispredicted branch
    // per listed pair).
    std::uint32_t touching[64];
    for (std::size_t i = lo; i < hi; ++i) {
      double e_fric = 0, e_visc = 0;
      const Vec3 xi = x[i], vi = v[i], wi = w[i];
      const double ri = r[i];
      const std::uint32_t q0 = first[i];
      const std::uint32_t q1 = own_end(first, pj, i, hi); // cross pairs: before the barrier
      std::uint32_t nt_ = 0;
      for (std::uint32_t q = q0; q < q1; ++q) {
        const Vec3 d = xi - x[pj[q]] + shift[img[q]];
        const double rs = ri + r[pj[q]];
        const bool touch = dot(d, d) < rs * rs;
        slot[q] = Reaction{};
        if constexpr (T) shear[q] = touch ? shear[q] : Vec3{};
        touching[nt_] = q;
        nt_ += touch ? 1u : 0u;
        if (nt_ == 64) [[unlikely]]
          nt_ = 63; // cannot happen for spheres; keeps the buffer safe
      }
      Vec3 fi = f[i], ti = t[i];
      for (std::uint32_t k = 0; k < nt_; ++k) {
        const std::uint32_t q = touching[k];
        const std::uint32_t j = pj[q];
        const Vec3 d = xi - x[j] + shift[img[q]];
        ContactForce c;
        law.template pair<V, T, E>(d, ri, r[j], vi, v[j], wi, w[j], meff[q], dt, shear[q], c);
        fi += c.f;
        slot[q].f = -c.f;
        f[j] += slot[q].f;
        if constexpr (T) {
          ti -= ri * c.nxft;
          slot[q].t = -r[j] * c.nxft;
          t[j] += slot[q].t;
        }
        if constexpr (E) {
          e_fric += c.slip_work;
          e_visc += c.visc_work;
        }
      }
      for (; ck < ce && cross[ck].i == i; ++ck) {
        if (!cross[ck].touch) continue;
        fi += cross[ck].f;
        if constexpr (T) ti -= ri * cross[ck].nxft;
        if constexpr (E) {
          e_fric += cross[ck].slip;
          e_visc += cross[ck].visc;
        }
      }
      f[i] = fi;
      t[i] = ti;
      if constexpr (E) {
        dfric[i] = e_fric;
        dvisc[i] = e_visc;
      }
    }
    add_busy(t_own);
  }
}

// The force pass without energy terms (every run that does not track the ledger): the same law
// and the same sums as force_pass(), restructured so that the contact law runs in SIMD lanes.
// Each thread's own pairs are scanned in pair order, the overlap test compacts the touching
// ones into a ContactBatch (structure of arrays), linear_contact_batch() evaluates the batch,
// and the results are scattered in batch (= pair) order to both members, so the results are
// bitwise those of force_pass<V, T, false> (test EngineForcePass.*).
template <class L, bool V, bool T> void System::contact_pass() {
  const bool par = balls.size() >= min_parallel_;
  const Vec3* x = balls.x.data();
  const Vec3* v = balls.v.data();
  const Vec3* w = balls.w.data();
  const double* r = balls.r.data();
  Vec3* f = balls.f.data();
  Vec3* t = balls.t.data();
  const std::uint32_t* first = pairs_.first.data();
  const std::uint32_t* pi = pairs_.i.data();
  const std::uint32_t* pj = pairs_.j.data();
  const std::uint8_t* img = pairs_.image.data();
  const double* meff = meff_.data();
  Vec3* shear = shear_.data();
  Reaction* slot = slot_.data();
  const Vec3* shift = shifts_.s.data();
  const L law = std::get<L>(law_);
  const double dt = dt_;
  const bool plan_ok = cross_plan_current();
  const int plan_nt = cross_.nt;
#pragma omp parallel if (par)
  {
    std::size_t lo, hi, ce;
    std::size_t ck =
        open_range<L, V, T, false>(plan_ok, plan_nt, lo, hi, ce); // next kept cross force
    const CrossContact* cross = cross_.out.data();
    const double t_own = omp_get_wtime();
    ContactBatch b;
    alignas(64) std::uint32_t bq[ContactBatch::kSize];
    // Balls of the batch with cross pairs: their kept cross-pair forces are added after the
    // batch is scattered. Ball i's cross pairs are its last pairs, and the batch's later pairs
    // (first members above i) add nothing to i, so this is the order of one thread.
    struct CrossWait {
      std::uint32_t i, k0, k1; // cross_.out[k0, k1)
    };
    static constexpr int kPending = 64;
    CrossWait pend[kPending];
    int npend = 0;
    // Evaluate the first m contacts of the batch, scatter the results in batch (= pair) order to
    // both members, then add the pending cross-pair forces. (m is passed by value: a captured
    // counter would live in memory.)
    auto flush = [&](int m) {
      law.template batch<V, T>(dt, m, b);
      for (int k = 0; k < m; ++k) {
        const std::uint32_t q = bq[k], i = pi[q], j = pj[q];
        const Vec3 fk{b.fx[k], b.fy[k], b.fz[k]};
        f[i] += fk;
        slot[q].f = -fk;
        f[j] += slot[q].f;
        if constexpr (T) {
          const Vec3 nxft{b.tx[k], b.ty[k], b.tz[k]};
          t[i] -= r[i] * nxft;
          slot[q].t = -r[j] * nxft;
          t[j] += slot[q].t;
          shear[q] = {b.ux[k], b.uy[k], b.uz[k]};
        }
      }
      for (int e = 0; e < npend; ++e) {
        const std::uint32_t i = pend[e].i;
        for (std::uint32_t k = pend[e].k0; k < pend[e].k1; ++k) {
          if (!cross[k].touch) continue;
          f[i] += cross[k].f;
          if constexpr (T) t[i] -= r[i] * cross[k].nxft;
        }
      }
      npend = 0;
    };
    int m = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t q0 = first[i];
      const std::uint32_t q1 = own_end(first, pj, i, hi); // cross pairs: before the barrier
      // A ball's pairs go into one batch when they fit (a ball with more than kSize listed
      // pairs is split over several; its sum stays in pair order).
      if (m + int(q1 - q0) > ContactBatch::kSize) {
        flush(m);
        m = 0;
      }
      const Vec3 xi = x[i], vi = v[i], wi = w[i];
      const double ri = r[i];
      for (std::uint32_t q = q0; q < q1;) {
        const std::uint32_t qe = std::min(q1, q + std::uint32_t(ContactBatch::kSize - m));
        const int m0 = m;
        // Overlap test, compacting the touching pairs without a branch (whether a listed pair
        // touches is unpredictable): every entry is written, the count advances only for a
        // contact, and the history of a pair that does not touch is cleared by a selected load.
        for (; q < qe; ++q) {
          const std::uint32_t j = pj[q];
          const Vec3 d = xi - x[j] + shift[img[q]];
          const double rs = ri + r[j];
          const std::uint32_t touch = dot(d, d) < rs * rs ? 1u : 0u;
          slot[q] = Reaction{};
          if constexpr (T) {
            // History kept bit for bit, or +0 (integer masks: the compiler keeps them
            // branch-free, where a select on doubles became a mispredicted branch).
            const std::uint64_t keep = 0 - std::uint64_t(touch);
            Vec3& u = shear[q];
            u.x = std::bit_cast<double>(std::bit_cast<std::uint64_t>(u.x) & keep);
            u.y = std::bit_cast<double>(std::bit_cast<std::uint64_t>(u.y) & keep);
            u.z = std::bit_cast<double>(std::bit_cast<std::uint64_t>(u.z) & keep);
          }
          b.dx[m] = d.x, b.dy[m] = d.y, b.dz[m] = d.z, b.rs[m] = rs;
          bq[m] = q;
          m += int(touch);
        }
        // The rest of the inputs, for the contacts only.
        for (int k = m0; k < m; ++k) {
          const std::uint32_t qk = bq[k], j = pj[qk];
          const Vec3 vr = vi - v[j];
          b.vx[k] = vr.x, b.vy[k] = vr.y, b.vz[k] = vr.z;
          b.meff[k] = meff[qk];
          if constexpr (L::kReducedRadius) b.rr[k] = ri * r[j] / (ri + r[j]);
          if constexpr (T) {
            const Vec3 ws = ri * wi + r[j] * w[j];
            b.wx[k] = ws.x, b.wy[k] = ws.y, b.wz[k] = ws.z;
            const Vec3 u = shear[qk];
            b.ux[k] = u.x, b.uy[k] = u.y, b.uz[k] = u.z;
          }
        }
        if (m == ContactBatch::kSize) {
          flush(m);
          m = 0;
        }
      }
      if (ck < ce && cross[ck].i == i) {
        // This ball's cross pairs are its last: their forces wait for the flush of its
        // batched ones (flushing here would cut the batches short at every such ball).
        if (npend == kPending) {
          flush(m);
          m = 0;
        }
        const std::size_t k0 = ck;
        while (ck < ce && cross[ck].i == i)
          ++ck;
        pend[npend++] = {std::uint32_t(i), std::uint32_t(k0), std::uint32_t(ck)};
      }
    }
    flush(m);
    add_busy(t_own);
  }
}

void System::forces() {
  if (fx_.energy) {
    diss_fric_.resize(balls.size());
    diss_visc_.resize(balls.size());
    diss_damp_.resize(balls.size());
    work_body_.resize(balls.size());
  }
  // Pass timing (set_pass_timing): each pass's wall-clock seconds on the calling thread.
  const bool timed = timing_;
  double t0 = timed ? omp_get_wtime() : 0.0;
  const auto lap = [&](double& acc) {
    if (!timed) return;
    const double t1 = omp_get_wtime();
    acc += t1 - t0;
    t0 = t1;
  };
  // The law and the effects become template arguments once per pass (no per-contact test).
  std::visit(
      [this](const auto& law) {
        using L = std::decay_t<decltype(law)>;
        if (fx_.energy)
          dispatch(
              [this](auto V, auto T) {
                force_pass<L, decltype(V)::value, decltype(T)::value, true>();
              },
              fx_.viscous, fx_.tangential);
        else
          dispatch(
              [this](auto V, auto T) { contact_pass<L, decltype(V)::value, decltype(T)::value>(); },
              fx_.viscous, fx_.tangential);
      },
      law_);
  lap(times_.contacts);
  if (fx_.walls) wall_pass();
  lap(times_.walls);
  if (fx_.bonds)
    std::visit(
        [this](const auto& law) {
          using L = std::decay_t<decltype(law)>;
          dispatch([this](auto V) { bond_pass<L, decltype(V)::value>(); }, fx_.viscous);
        },
        law_);
  lap(times_.bonds);
}

// Add the bond forces, body forces and local damping to the contact sums, and kick the
// velocities by `kick` (dt/2; 0 at initialisation).
template <bool G, bool D, bool E, bool B> void System::finish_pass(double kick) {
  const bool par = balls.size() >= min_parallel_;
  const std::size_t n = balls.size();
  Vec3* v = balls.v.data();
  Vec3* w = balls.w.data();
  Vec3* f = balls.f.data();
  Vec3* t = balls.t.data();
  const double* m = balls.m.data();
  const double* inv_m = balls.inv_m.data();
  const double* inv_i = balls.inv_i.data();
  const std::uint32_t* bfirst = bond_first_.data();
  const std::uint32_t* blist = bond_of_ball_.data();
  const BondSlot* bslot = bond_slot_.data();
  const double* rb = balls.r.data();
  const Vec3 g = gravity_;
  const double alpha = alpha_;
  const double dt = dt_;
  double* ddamp = E ? diss_damp_.data() : nullptr;
  double* wbody = E ? work_body_.data() : nullptr;
#pragma omp parallel if (par)
  {
    std::size_t b0, b1;
    ball_range(omp_get_num_threads(), omp_get_thread_num(), b0, b1);
    for (std::size_t b = b0; b < b1; ++b) {
      Vec3 fb = f[b], tb = t[b];
      if constexpr (B) {
        // This ball's bonds in bond order (first member: +F; second: -F; torque -r nxft both).
        for (std::uint32_t k = bfirst[b]; k < bfirst[b + 1]; ++k) {
          const std::uint32_t e = blist[k];
          const BondSlot& sl = bslot[e >> 1];
          fb += (e & 1u) ? -sl.f : sl.f;
          tb -= rb[b] * sl.nxft;
        }
      }
      if constexpr (G) {
        fb += m[b] * g;
        if constexpr (E) wbody[b] = m[b] * dot(g, v[b]) * dt;
      }
      if constexpr (D) {
        // PFC local damping (Cundall 1987): each component of force and torque loses
        // alpha |F_k| against the sign of the matching velocity component.
        if constexpr (E) ddamp[b] = 0;
        for (int k = 0; k < 3; ++k) {
          const double fd =
              -alpha * std::abs(fb[k]) * (v[b][k] > 0 ? 1.0 : (v[b][k] < 0 ? -1.0 : 0.0));
          const double td =
              -alpha * std::abs(tb[k]) * (w[b][k] > 0 ? 1.0 : (w[b][k] < 0 ? -1.0 : 0.0));
          if constexpr (E) ddamp[b] -= (fd * v[b][k] + td * w[b][k]) * dt;
          fb[k] += fd;
          tb[k] += td;
        }
      }
      f[b] = fb;
      t[b] = tb;
      v[b] += (kick * inv_m[b]) * fb;
      w[b] += (kick * inv_i[b]) * tb;
    }
  }
  if constexpr (E) {
    // Per-ball dissipation summed in ball order: the same for any number of threads.
    double fr = 0, vi = 0, da = 0, bo = 0;
    for (std::size_t b = 0; b < n; ++b) {
      fr += diss_fric_[b];
      vi += diss_visc_[b];
      if constexpr (D) da += ddamp[b];
      if constexpr (G) bo += wbody[b];
    }
    ledger_.friction += fr;
    ledger_.viscous += vi;
    ledger_.local_damping += da;
    ledger_.body_work += bo;
  }
}

void System::finish(double kick) {
  if (drag_ > 0) {
    // Background drag (set_drag) on the force and torque sums of this step, at the half-step
    // velocities the local damping also sees; its dissipation in ball order (thread-count
    // independent) into the ledger's viscous entry.
    const bool par = balls.size() >= min_parallel_;
    const double c = drag_;
#pragma omp parallel for schedule(static) if (par)
    for (std::size_t b = 0; b < balls.size(); ++b) {
      // The inertial mass and inertia (density scaling included): v decays as exp(-c t).
      balls.f[b] -= (c / balls.inv_m[b]) * balls.v[b];
      balls.t[b] -= (c / balls.inv_i[b]) * balls.w[b];
    }
    if (fx_.energy)
      for (std::size_t b = 0; b < balls.size(); ++b)
        ledger_.viscous += c * dt_ *
                           (dot(balls.v[b], balls.v[b]) / balls.inv_m[b] +
                            dot(balls.w[b], balls.w[b]) / balls.inv_i[b]);
  }
  dispatch(
      [this, kick](auto G, auto D, auto E, auto B) {
        finish_pass<decltype(G)::value, decltype(D)::value, decltype(E)::value, decltype(B)::value>(
            kick);
      },
      fx_.gravity, fx_.local_damping, fx_.energy, fx_.bonds);
}

void System::step() {
  const bool timed = timing_;
  double tp = timed ? omp_get_wtime() : 0.0;
  const auto lap = [&](double& acc) {
    if (!timed) return;
    const double t = omp_get_wtime();
    acc += t - tp;
    tp = t;
  };
  if (timed) {
    // What this step's passes visit: its bonds here, its listed pairs after a rebuild if any.
    ++times_.steps;
    times_.bond_steps += double(bonds.size());
  }
  const bool par = balls.size() >= min_parallel_;
  const double dt = dt_, h = 0.5 * dt_;
  Vec3* x = balls.x.data();
  Vec3* v = balls.v.data();
  Vec3* w = balls.w.data();
  const Vec3* f = balls.f.data();
  const Vec3* t = balls.t.data();
  const double* inv_m = balls.inv_m.data();
  const double* inv_i = balls.inv_i.data();
  const Vec3 lo = box.lo;
  const Vec3 ratio = ns_.ratio(box.length());
  prepare_split(par ? std::max(1, omp_get_max_threads()) : 1);
  // Runaway guard, one comparison per ball: a position that is no longer finite (a velocity
  // that is not makes it so in the same step) gives a displacement that fails it, NaN
  // included, and so does a spin that is not finite (0 x its sum is NaN then, 0 otherwise).
  // The escape bounds are checked at every rebuild (rebuild()).
  constexpr double big = std::numeric_limits<double>::max();
  double dmax2 = 0;
  int bad = 0;
#pragma omp parallel reduction(max : dmax2) reduction(| : bad) if (par)
  {
    std::size_t b0, b1;
    ball_range(omp_get_num_threads(), omp_get_thread_num(), b0, b1);
#pragma omp simd reduction(max : dmax2) reduction(| : bad)
    for (std::size_t b = b0; b < b1; ++b) {
      v[b] += (h * inv_m[b]) * f[b];
      w[b] += (h * inv_i[b]) * t[b];
      x[b] += dt * v[b];
      const Vec3 d = ns_.displacement(x[b], b, lo, ratio);
      const double dd = dot(d, d);
      dmax2 = std::max(dmax2, dd);
      const Vec3 wb = w[b];
      bad |= int(!(dd + 0.0 * (wb.x + wb.y + wb.z) <= big));
    }
  }
  if (bad) check_runaway();
  double dmax = std::sqrt(dmax2);
  if (fx_.walls) {
    // Walls move relative to the balls too: their travel since the rebuild adds up.
    move_walls();
    dmax += *std::max_element(wall_travel_.begin(), wall_travel_.end());
  }
  lap(times_.drift);
  if (force_rebuild_ || ns_.needs_rebuild(dmax * dmax, box.length())) rebuild();
  lap(times_.rebuild);
  if (timed) times_.pair_steps += double(pairs_.size());
  forces(); // times its own passes
  if (timed) tp = omp_get_wtime();
  finish(h);
  lap(times_.finish);
  deform();
  lap(times_.deform);
  ++step_;
  time_ += dt;
}

bool System::runaway() const {
  constexpr double big = std::numeric_limits<double>::max();
  Vec3 elo = escape_lo_, ehi = escape_hi_;
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a]) elo[a] = -big, ehi[a] = big;
  const std::size_t n = balls.size();
  const Vec3* x = balls.x.data();
  const Vec3* v = balls.v.data();
  const Vec3* w = balls.w.data();
  int bad = 0;
#pragma omp parallel for simd reduction(| : bad) if (n >= min_parallel_)
  for (std::size_t b = 0; b < n; ++b) {
    const Vec3 xb = x[b], vb = v[b], wb = w[b];
    bad |=
        int(!(xb.x >= elo.x && xb.x <= ehi.x && xb.y >= elo.y && xb.y <= ehi.y && xb.z >= elo.z &&
              xb.z <= ehi.z && std::abs(vb.x) + std::abs(vb.y) + std::abs(vb.z) <= big &&
              std::abs(wb.x) + std::abs(wb.y) + std::abs(wb.z) <= big));
  }
  return bad != 0;
}

void System::check_runaway() const {
  auto finite = [](const Vec3& a) {
    return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
  };
  auto vec = [](const Vec3& a) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", a.x, a.y, a.z); };
  const long step = step_ + 1;
  // The first ball in ball order with a non-finite quantity; then the first one out of bounds.
  for (std::size_t b = 0; b < balls.size(); ++b) {
    std::string what;
    const std::pair<const char*, Vec3> q[] = {{"force", balls.f[b]},
                                              {"torque", balls.t[b]},
                                              {"velocity", balls.v[b]},
                                              {"spin", balls.w[b]},
                                              {"position", balls.x[b]}};
    for (const auto& [name, val] : q)
      if (!finite(val)) what += fmt::format("{}{} {}", what.empty() ? "" : ", ", name, vec(val));
    if (!what.empty())
      throw NumericalError(fmt::format(
          "the run went non-finite in step {} (t = {:.6g} s): ball {} (index {}) has {}; the "
          "time step {:.4g} s may be above the critical one or an input out of its physical "
          "range",
          step, time_, balls.id[b], b, what, dt_));
  }
  for (std::size_t b = 0; b < balls.size(); ++b)
    for (int a = 0; a < 3; ++a) {
      if (box.periodic[a]) continue;
      const double c = balls.x[b][a];
      if (c >= escape_lo_[a] && c <= escape_hi_[a]) continue;
      throw NumericalError(fmt::format(
          "ball {} (index {}) left the domain in step {} (t = {:.6g} s): position {}, velocity "
          "{} m/s; along {} it must stay in [{:.6g}, {:.6g}] m (the box and its escape margin); "
          "a wall missing, too soft, or a time step too large",
          balls.id[b], b, step, time_, vec(balls.x[b]), vec(balls.v[b]), "xyz"[a], escape_lo_[a],
          escape_hi_[a]));
    }
  // Nothing to name: every quantity finite and inside the bounds (a displacement beyond 1e154 m
  // overflowed its square); the rebuild that such a step triggers checks again.
}

void System::set_cell_stress_control(int axis, double target, double max_rate, double alpha) {
  if (axis < 0 || axis > 2 || !(max_rate > 0) || !(alpha > 0 && alpha <= 1))
    throw NumericalError("cell stress control needs an axis 0..2, max_rate > 0, 0 < alpha <= 1");
  cell_servo_[axis] = {true, target, max_rate, alpha};
}

// Love-Weber virial of the cell, V sigma_aa = sum d_a F_a, over contacts and bonds (bond forces
// are a bonded pair's only force, so a bonded sample leaving them out is servoed on the wrong
// stress), and the cell's affine stiffness sum k_n d_a^4 / |d|^2 over touching contacts and
// intact bonds: a uniform strain rate eps_a changes the normal force of an interaction along d
// by k_n d_a^2 eps_a / |d|, hence V sigma_aa by k_n d_a^4 / |d|^2 eps_a.
void System::cell_virial(double vs[3], double k[3]) const {
  for (int a = 0; a < 3; ++a)
    vs[a] = k[a] = 0;
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const Vec3 fq = -slot_[q].f;
    if (fq == Vec3{}) continue;
    const Vec3 d = pair_separation(q);
    const double d2 = dot(d, d);
    const double ri = balls.r[pairs_.i[q]], rj = balls.r[pairs_.j[q]];
    const double kn = std::visit(
        [&](const auto& l) {
          return l.normal_stiffness(ri + rj - std::sqrt(d2), ri * rj / (ri + rj));
        },
        law_);
    for (int a = 0; a < 3; ++a) {
      vs[a] += d[a] * fq[a];
      k[a] += kn * d[a] * d[a] * d[a] * d[a] / d2;
    }
  }
  if (!fx_.bonds) return;
  const Vec3 len = box.length();
  for (std::size_t b = 0; b < bonds.size() && b < bond_slot_.size(); ++b) {
    const Vec3 fb = bond_slot_[b].f; // force on bonds.i (also a just shear-broken contact's)
    if (fb == Vec3{} && !bonds.alive[b]) continue;
    Vec3 d = balls.x[bonds.i[b]] - balls.x[bonds.j[b]];
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) d[a] -= len[a] * std::nearbyint(d[a] / len[a]);
    const double d2 = dot(d, d);
    for (int a = 0; a < 3; ++a) {
      vs[a] += d[a] * fb[a];
      if (bonds.alive[b]) k[a] += bonds.kn[b] * d[a] * d[a] * d[a] * d[a] / d2;
    }
  }
}

void System::cell_servo(const double vs[3], const double k[3]) {
  const double vol = box.volume();
  const Vec3 len = box.length();
  for (int a = 0; a < 3; ++a) {
    const auto& c = cell_servo_[a];
    if (!c.on) continue;
    const double sigma = vs[a] / vol, stiff = k[a] / vol;
    double rate = stiff > 0 ? c.alpha * (sigma - c.target) / (stiff * dt_)
                            : (sigma > c.target ? c.max_rate : -c.max_rate);
    rate = std::clamp(rate, -c.max_rate, c.max_rate);
    box_velocity_[a] = rate * len[a];
  }
}

void System::deform() {
  bool servo = false;
  for (const auto& c : cell_servo_)
    servo = servo || c.on;
  double vs[3] = {0, 0, 0}, kc[3] = {0, 0, 0};
  if (servo || (fx_.energy && !(box_velocity_ == Vec3{}))) cell_virial(vs, kc);
  if (servo) cell_servo(vs, kc);
  if (box_velocity_ == Vec3{}) return;
  const Vec3 l0 = box.length();
  Vec3 l1 = l0 + dt_ * box_velocity_;
  Vec3 s{1, 1, 1};
  for (int k = 0; k < 3; ++k) {
    if (box_velocity_[k] == 0) continue;
    if (!box.periodic[k])
      throw NumericalError(fmt::format("box velocity on open axis {}: only a periodic axis "
                                       "deforms with the cell",
                                       "xyz"[k]));
    if (!(l1[k] > 0)) throw NumericalError("periodic box collapsed to zero length");
    s[k] = l1[k] / l0[k];
  }
  if (fx_.energy) {
    // Work done on the sample by the deforming cell: -V sigma_kk d eps_kk with compression
    // positive stress and d eps_kk = -(dL/L): W = sum_k sigma_kk V (-dL_k / L_k), where
    // V sigma_kk = sum of d_k F_k over contacts and bonds (Love-Weber; kinetic part neglected).
    for (int a = 0; a < 3; ++a)
      ledger_.boundary_work += vs[a] * (-(l1[a] - l0[a]) / l0[a]);
  }
  const std::size_t n = balls.size();
  Vec3* x = balls.x.data();
  const Vec3 lo = box.lo;
  const bool par = n >= min_parallel_;
#pragma omp parallel if (par)
  {
    std::size_t b0, b1;
    ball_range(omp_get_num_threads(), omp_get_thread_num(), b0, b1);
    for (std::size_t b = b0; b < b1; ++b)
      x[b] = lo + hadamard(x[b] - lo, s);
  }
  box.hi = box.lo + l1;
  shifts_.update(l1);
}

} // namespace clastic::dem
