// Planar walls of a System: candidates at rebuilds, the contact pass, servo motion.
#include "clastic/dem/engine/system.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace clastic::dem {

void System::wall_candidates() {
  const std::size_t nw = walls.size(), n = balls.size();
  fx_.walls = nw > 0;
  // Carry each (wall, ball) shear history over: both candidate lists are sorted by ball.
  std::vector<std::vector<std::uint32_t>> old_cand = std::move(wall_cand_);
  std::vector<std::vector<Vec3>> old_shear = std::move(wall_shear_);
  wall_cand_.assign(nw, {});
  wall_shear_.assign(nw, {});
  wall_state_.resize(nw);
  const double skin = ns_.skin();
  for (std::size_t k = 0; k < nw; ++k) {
    const Wall& wl = walls[k];
    for (std::size_t b = 0; b < n; ++b)
      if (dot(balls.x[b] - wl.point, wl.normal) < balls.r[b] + skin)
        wall_cand_[k].push_back(std::uint32_t(b));
    wall_shear_[k].assign(wall_cand_[k].size(), Vec3{});
    if (k < old_cand.size()) {
      std::size_t o = 0;
      for (std::size_t c = 0; c < wall_cand_[k].size(); ++c) {
        while (o < old_cand[k].size() && old_cand[k][o] < wall_cand_[k][c])
          ++o;
        if (o < old_cand[k].size() && old_cand[k][o] == wall_cand_[k][c])
          wall_shear_[k][c] = old_shear[k][o];
      }
    }
    wall_travel_[k] = 0;
  }
}

void System::wall_pass() {
  std::visit([this](const auto& law) { wall_pass_law(law); }, law_);
}

// Each wall with the wall form of the contact law (its own kn, ks, mu for the linear law).
template <class L> void System::wall_pass_law(const L& law) {
  const double dt = dt_;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Wall wl = walls[k];
    const L wlaw = law.wall(wl);
    const bool tangential = wlaw.tangential();
    const auto& cand = wall_cand_[k];
    auto& shear = wall_shear_[k];
    const std::size_t nc = cand.size();
    wall_force_.resize(std::max(wall_force_.size(), nc));
    const bool par = nc >= min_parallel_;
    // Each candidate is a distinct ball: adding into its force is race-free; walls are taken
    // one after the other, so every ball sums them in wall order.
#pragma omp parallel for schedule(static) if (par)
    for (std::size_t c = 0; c < nc; ++c) {
      const std::uint32_t b = cand[c];
      const double rb = balls.r[b];
      const double delta = rb - dot(balls.x[b] - wl.point, wl.normal);
      if (delta <= 0) {
        shear[c] = {};
        wall_force_[c] = {};
        continue;
      }
      const Vec3 n = wl.normal;
      const WallContactForce wf = wlaw.wall_contact(
          delta, n, rb, 1.0 / balls.inv_m[b], balls.v[b] - wl.velocity, balls.w[b], dt, shear[c]);
      if (tangential) balls.t[b] -= rb * cross(n, wf.ft);
      balls.f[b] += wf.f;
      wall_force_[c] = wf.f;
    }
    WallState& st = wall_state_[k];
    st.force = {};
    st.n_contacts = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      if (wall_force_[c] == Vec3{}) continue;
      st.force -= wall_force_[c];
      ++st.n_contacts;
      st.work += dot(wall_force_[c], wl.velocity) * dt;
    }
    st.stress = -dot(st.force, wl.normal) / wl.area;
  }
}

std::array<double, 6> System::wall_virial() const {
  std::array<double, 6> out{};
  std::visit(
      [&](const auto& law) {
        for (std::size_t k = 0; k < walls.size() && k < wall_cand_.size(); ++k) {
          const Wall& wl = walls[k];
          const auto& cand = wall_cand_[k];
          for (std::size_t c = 0; c < cand.size(); ++c) {
            const std::uint32_t b = cand[c];
            const double dist = dot(balls.x[b] - wl.point, wl.normal);
            const double delta = balls.r[b] - dist;
            if (delta <= 0) continue;
            // The elastic force of wall_pass (linear: kn delta n plus the tangential spring), whose
            // stored history is already limited to mu F_n.
            const Vec3 f =
                law.wall(wl).elastic_force(delta, balls.r[b], wl.normal, wall_shear_[k][c]);
            // Compression positive, as the pair term d (x) F with d = x_i - x_j: each contact of a
            // ball adds -(x_c - x_b) (x) F, here (dist n) (x) F.
            const Vec3 d = dist * wl.normal;
            out[0] += d.x * f.x;
            out[1] += d.y * f.y;
            out[2] += d.z * f.z;
            out[3] += 0.5 * (d.y * f.z + d.z * f.y);
            out[4] += 0.5 * (d.x * f.z + d.z * f.x);
            out[5] += 0.5 * (d.x * f.y + d.y * f.x);
          }
        }
      },
      law_);
  return out;
}

void System::move_walls() {
  for (std::size_t k = 0; k < walls.size(); ++k) {
    Wall& wl = walls[k];
    if (wl.servo) {
      // PFC servo: G = alpha A / (kn N_c dt); retreat along -n when over the target.
      const WallState& st = wall_state_[k];
      const double g = wl.alpha * wl.area / (wl.kn * double(std::max(1L, st.n_contacts)) * dt_);
      double vn = -g * (st.stress - wl.target);
      const double cap = std::min(wl.v_max, 0.5 * ns_.skin() / dt_);
      vn = std::clamp(vn, -cap, cap);
      wl.velocity = vn * wl.normal;
    }
    wl.point += dt_ * wl.velocity;
    wall_travel_[k] += dt_ * norm(wl.velocity);
  }
}

} // namespace clastic::dem
