#include "clastic/dem/system.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace clastic::dem {

void System::set_contact_law(const LinearContact& law) {
  if (!(law.kn > 0)) throw NumericalError(fmt::format("contact kn = {:g}: must be > 0", law.kn));
  if (law.mu > 0 && !(law.kt > 0))
    throw NumericalError(
        fmt::format("contact friction mu = {:g} needs a tangential stiffness kt > 0", law.mu));
  law_ = law;
  fx_.contact = true;
  fx_.tangential = law.mu > 0 && law.kt > 0;
  fx_.viscous = law.gamma_n > 0 || law.gamma_t > 0;
}

void System::set_gravity(Vec3 g) {
  gravity_ = g;
  fx_.gravity = !(g == Vec3{});
}

void System::set_local_damping(double alpha) {
  alpha_ = alpha;
  fx_.local_damping = alpha > 0;
}

void System::init() {
  if (!(dt_ > 0)) throw NumericalError("time step not set (dt must be > 0)");
  shifts_.update(box.length());
  pairs_ = {};
  rebuild();
  forces();
  finish(0.0);
}

void System::rebuild() {
  const bool par = balls.size() >= min_parallel_;
  // Carry contact history over: old and new lists are both sorted by (i, j).
  std::swap(old_pairs_, pairs_);
  std::swap(old_shear_, shear_);
  ns_.build(balls, box, pairs_);
  const std::size_t n = balls.size(), np = pairs_.size();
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
      while (o < oe && old_pairs_.j[o] < pairs_.j[q]) ++o;
      if (o < oe && old_pairs_.j[o] == pairs_.j[q]) shear_[q] = old_shear_[o];
    }
  }
  shifts_.update(box.length());
}

template <bool V, bool T, bool E> void System::force_pass() {
  const bool par = balls.size() >= min_parallel_;
  const std::size_t n = balls.size();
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
  const LinearContact law = law_;
  const double dt = dt_;
  double* dfric = E ? diss_fric_.data() : nullptr;
  double* dvisc = E ? diss_visc_.data() : nullptr;
#pragma omp parallel if (par)
  {
    // Indices of this ball's touching pairs: the overlap test runs branch-free over all listed
    // pairs first, so that the contact law loops over contacts only (no mispredicted branch
    // per listed pair).
    std::uint32_t touching[64];
#pragma omp for schedule(static, 64)
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 fi{}, ti{};
      double e_fric = 0, e_visc = 0;
      const Vec3 xi = x[i], vi = v[i], wi = w[i];
      const double ri = r[i];
      const std::uint32_t q0 = first[i], q1 = first[i + 1];
      std::uint32_t nt = 0;
      for (std::uint32_t q = q0; q < q1; ++q) {
        const Vec3 d = xi - x[pj[q]] + shift[img[q]];
        const double rs = ri + r[pj[q]];
        const bool touch = dot(d, d) < rs * rs;
        slot[q] = Reaction{};
        if constexpr (T) shear[q] = touch ? shear[q] : Vec3{};
        touching[nt] = q;
        nt += touch ? 1u : 0u;
        if (nt == 64) [[unlikely]] nt = 63; // cannot happen for spheres; keeps the buffer safe
      }
      for (std::uint32_t k = 0; k < nt; ++k) {
        const std::uint32_t q = touching[k];
        const std::uint32_t j = pj[q];
        const Vec3 d = xi - x[j] + shift[img[q]];
        ContactForce c;
        linear_contact<V, T, E>(law, d, ri, r[j], vi, v[j], wi, w[j], meff[q], dt, shear[q], c);
        fi += c.f;
        slot[q].f = -c.f;
        if constexpr (T) {
          ti -= ri * c.nxft;
          slot[q].t = -r[j] * c.nxft;
        }
        if constexpr (E) {
          e_fric += c.slip_work;
          e_visc += c.visc_work;
        }
      }
      f[i] = fi;
      t[i] = ti;
      if constexpr (E) {
        dfric[i] = e_fric;
        dvisc[i] = e_visc;
      }
    }
  }
}

void System::forces() {
  if (fx_.energy) {
    diss_fric_.resize(balls.size());
    diss_visc_.resize(balls.size());
    diss_damp_.resize(balls.size());
    work_body_.resize(balls.size());
  }
  const int key = (fx_.viscous ? 1 : 0) | (fx_.tangential ? 2 : 0) | (fx_.energy ? 4 : 0);
  switch (key) {
  case 0: force_pass<false, false, false>(); break;
  case 1: force_pass<true, false, false>(); break;
  case 2: force_pass<false, true, false>(); break;
  case 3: force_pass<true, true, false>(); break;
  case 4: force_pass<false, false, true>(); break;
  case 5: force_pass<true, false, true>(); break;
  case 6: force_pass<false, true, true>(); break;
  default: force_pass<true, true, true>(); break;
  }
}

// Sum the reactions of the pairs where the ball is second member, add body forces and local
// damping, and kick the velocities by `kick` (dt/2; 0 at initialisation).
template <bool G, bool D, bool E> void System::finish_pass(double kick) {
  const bool par = balls.size() >= min_parallel_;
  const std::size_t n = balls.size();
  Vec3* v = balls.v.data();
  Vec3* w = balls.w.data();
  Vec3* f = balls.f.data();
  Vec3* t = balls.t.data();
  const double* m = balls.m.data();
  const double* inv_m = balls.inv_m.data();
  const double* inv_i = balls.inv_i.data();
  const std::uint32_t* jfirst = pairs_.jfirst.data();
  const std::uint32_t* jpairs = pairs_.jpairs.data();
  const Reaction* slot = slot_.data();
  const Vec3 g = gravity_;
  const double alpha = alpha_;
  const double dt = dt_;
  double* ddamp = E ? diss_damp_.data() : nullptr;
  double* wbody = E ? work_body_.data() : nullptr;
#pragma omp parallel for schedule(static) if (par)
  for (std::size_t b = 0; b < n; ++b) {
    Vec3 fb = f[b], tb = t[b];
    for (std::uint32_t k = jfirst[b]; k < jfirst[b + 1]; ++k) {
      const Reaction& rq = slot[jpairs[k]];
      fb += rq.f;
      tb += rq.t; // zero without tangential forces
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
        const double fd = -alpha * std::abs(fb[k]) * (v[b][k] > 0 ? 1.0 : (v[b][k] < 0 ? -1.0 : 0.0));
        const double td = -alpha * std::abs(tb[k]) * (w[b][k] > 0 ? 1.0 : (w[b][k] < 0 ? -1.0 : 0.0));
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
  const int key = (fx_.gravity ? 1 : 0) | (fx_.local_damping ? 2 : 0) | (fx_.energy ? 4 : 0);
  switch (key) {
  case 0: finish_pass<false, false, false>(kick); break;
  case 1: finish_pass<true, false, false>(kick); break;
  case 2: finish_pass<false, true, false>(kick); break;
  case 3: finish_pass<true, true, false>(kick); break;
  case 4: finish_pass<false, false, true>(kick); break;
  case 5: finish_pass<true, false, true>(kick); break;
  case 6: finish_pass<false, true, true>(kick); break;
  default: finish_pass<true, true, true>(kick); break;
  }
}

void System::step() {
  const bool par = balls.size() >= min_parallel_;
  const std::size_t n = balls.size();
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
  double dmax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : dmax2) if (par)
  for (std::size_t b = 0; b < n; ++b) {
    v[b] += (h * inv_m[b]) * f[b];
    w[b] += (h * inv_i[b]) * t[b];
    x[b] += dt * v[b];
    const Vec3 d = ns_.displacement(x[b], b, lo, ratio);
    dmax2 = std::max(dmax2, dot(d, d));
  }
  if (ns_.needs_rebuild(dmax2, box.length())) rebuild();
  forces();
  finish(h);
  deform();
  ++step_;
  time_ += dt;
}

void System::deform() {
  if (box_velocity_ == Vec3{}) return;
  const Vec3 l0 = box.length();
  Vec3 l1 = l0 + dt_ * box_velocity_;
  Vec3 s{1, 1, 1};
  for (int k = 0; k < 3; ++k) {
    if (box_velocity_[k] == 0) continue;
    if (!box.periodic[k])
      throw NumericalError(fmt::format("box velocity on open axis {}: only a periodic axis "
                                       "deforms with the cell", "xyz"[k]));
    if (!(l1[k] > 0)) throw NumericalError("periodic box collapsed to zero length");
    s[k] = l1[k] / l0[k];
  }
  if (fx_.energy) {
    // Work done on the sample by the deforming cell: -V sigma_kk d eps_kk with compression
    // positive stress and d eps_kk = -(dL/L): W = sum_k sigma_kk V (-dL_k / L_k), where
    // V sigma_kk = sum over pairs of d_k F_k (Love-Weber; kinetic part neglected).
    double vs[3] = {0, 0, 0};
    for (std::size_t q = 0; q < pairs_.size(); ++q) {
      const Vec3 d = pair_separation(q);
      const Vec3 fq = -slot_[q].f;
      for (int k = 0; k < 3; ++k) vs[k] += d[k] * fq[k];
    }
    for (int k = 0; k < 3; ++k) ledger_.boundary_work += vs[k] * (-(l1[k] - l0[k]) / l0[k]);
  }
  const std::size_t n = balls.size();
  Vec3* x = balls.x.data();
  const Vec3 lo = box.lo;
  const bool par = n >= min_parallel_;
#pragma omp parallel for schedule(static) if (par)
  for (std::size_t b = 0; b < n; ++b) x[b] = lo + hadamard(x[b] - lo, s);
  box.hi = box.lo + l1;
  shifts_.update(l1);
}

} // namespace clastic::dem
