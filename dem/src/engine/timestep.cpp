// Critical time step, automatic time step and density scaling; set-up validation of the
// combination of effects.
#include "clastic/dem/engine/system.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clastic::dem {

// Per ball and axis a, translational K_a = sum kn n_a^2 + kt (1 - n_a^2) and rotational
// K_rot,a = sum kt r^2 (1 - n_a^2) over touching contacts, intact bonds and walls, kn and kt
// the tangent stiffnesses of the contact law at each contact's overlap (linear: kn, kt).
void System::stiffness(std::vector<Vec3>& kt, std::vector<Vec3>& kr) const {
  const std::size_t n = balls.size();
  kt.assign(n, Vec3{});
  kr.assign(n, Vec3{});
  auto add = [&](std::uint32_t b, Vec3 nrm, double k_n, double k_t) {
    for (int a = 0; a < 3; ++a) {
      const double na2 = nrm[a] * nrm[a];
      kt[b][a] += k_n * na2 + k_t * (1 - na2);
      kr[b][a] += k_t * balls.r[b] * balls.r[b] * (1 - na2);
    }
  };
  std::visit(
      [&](const auto& law) {
        for (std::size_t q = 0; q < pairs_.size(); ++q) {
          const Vec3 d = pair_separation(q);
          const double ri = balls.r[pairs_.i[q]], rj = balls.r[pairs_.j[q]];
          const double rs = ri + rj;
          if (dot(d, d) >= rs * rs) continue;
          const Vec3 u = d * (1.0 / norm(d));
          const double delta = rs - norm(d), rstar = ri * rj / rs;
          const double kn = law.normal_stiffness(delta, rstar);
          const double ktc = fx_.tangential ? law.tangential_stiffness(delta, rstar) : 0.0;
          add(pairs_.i[q], u, kn, ktc);
          add(pairs_.j[q], u, kn, ktc);
        }
        for (std::size_t k = 0; k < bonds.size(); ++k) {
          if (!bonds.alive[k]) continue;
          // Nearest image, as the bond pass takes it (a bond across the periodic boundary).
          Vec3 d = balls.x[bonds.i[k]] - balls.x[bonds.j[k]];
          for (int a = 0; a < 3; ++a)
            if (box.periodic[a]) d[a] -= box.length()[a] * std::nearbyint(d[a] / box.length()[a]);
          const Vec3 u = d * (1.0 / norm(d));
          add(bonds.i[k], u, bonds.kn[k], bonds.ks[k]);
          add(bonds.j[k], u, bonds.kn[k], bonds.ks[k]);
        }
        for (std::size_t w = 0; w < walls.size() && w < wall_cand_.size(); ++w) {
          const auto wlaw = law.wall(walls[w]);
          for (std::uint32_t b : wall_cand_[w]) {
            const double delta = balls.r[b] - dot(balls.x[b] - walls[w].point, walls[w].normal);
            if (delta > 0)
              add(b, walls[w].normal, wlaw.normal_stiffness(delta, balls.r[b]),
                  walls[w].friction > 0 ? wlaw.tangential_stiffness(delta, balls.r[b]) : 0.0);
          }
        }
        // A ball without contacts: one contact of the law's free stiffness (linear: kn; it will
        // collide).
        for (std::size_t b = 0; b < n; ++b) {
          const double kf = law.free_stiffness(balls.r[b]);
          for (int a = 0; a < 3; ++a)
            kt[b][a] = std::max(kt[b][a], kf);
        }
      },
      law_);
}

double System::critical_time_step() const {
  std::vector<Vec3> kt, kr;
  stiffness(kt, kr);
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < balls.size(); ++b) {
    const double m = 1.0 / balls.inv_m[b], inertia = 1.0 / balls.inv_i[b];
    for (int a = 0; a < 3; ++a) {
      dt = std::min(dt, std::sqrt(m / kt[b][a]));
      if (kr[b][a] > 0) dt = std::min(dt, std::sqrt(inertia / kr[b][a]));
    }
  }
  return dt;
}

void System::update_time_step() {
  if (fx_.density_scaling) {
    // m_b' = max(m_b, K_b (dt / safety)^2) over the axes; inertia scaled alike.
    if (mass_phys_.size() != balls.size()) mass_phys_ = balls.m;
    std::vector<Vec3> kt, kr;
    stiffness(kt, kr);
    const double h = dt_ / safety_;
    for (std::size_t b = 0; b < balls.size(); ++b) {
      double scale = 1;
      const double m = mass_phys_[b], inertia = 0.4 * m * balls.r[b] * balls.r[b];
      for (int a = 0; a < 3; ++a) {
        scale = std::max(scale, kt[b][a] * h * h / m);
        if (kr[b][a] > 0) scale = std::max(scale, kr[b][a] * h * h / inertia);
      }
      balls.inv_m[b] = 1.0 / (scale * m);
      balls.inv_i[b] = 1.0 / (scale * inertia);
    }
    for (std::size_t q = 0; q < pairs_.size(); ++q)
      meff_[q] = 1.0 / (balls.inv_m[pairs_.i[q]] + balls.inv_m[pairs_.j[q]]);
  } else if (fx_.auto_dt) {
    dt_ = safety_ * critical_time_step();
  }
}

std::pair<double, double> System::mass_scale() const {
  if (!fx_.density_scaling || mass_phys_.empty()) return {1.0, 1.0};
  double mx = 1, sum = 0;
  for (std::size_t b = 0; b < balls.size(); ++b) {
    const double s = 1.0 / (balls.inv_m[b] * mass_phys_[b]);
    mx = std::max(mx, s);
    sum += s;
  }
  return {mx, sum / double(balls.size())};
}

// Combinations that cannot work are rejected here, naming both effects.
void System::validate() const {
  std::visit(
      [](const auto& l) {
        if (const std::string p = l.problem(); !p.empty())
          throw NumericalError("no contact law set (" + p + ")");
      },
      law_);
  if (fx_.auto_dt && fx_.density_scaling)
    throw NumericalError("automatic time step and density scaling are incompatible: density "
                         "scaling fixes dt and scales masses, the automatic step fixes masses");
  if (!fx_.auto_dt && !(dt_ > 0)) throw NumericalError("time step not set (dt must be > 0)");
  for (int a = 0; a < 3; ++a) {
    if (fx_.gravity && box.periodic[a] && gravity_[a] != 0)
      throw NumericalError(fmt::format("gravity and the periodic cell are incompatible along {}: "
                                       "nothing supports the weight",
                                       "xyz"[a]));
    if (cell_servo_[a].on && !box.periodic[a])
      throw NumericalError(fmt::format("cell stress control along open axis {}: only a periodic "
                                       "axis deforms with the cell",
                                       "xyz"[a]));
    if (box_velocity_[a] != 0 && !box.periodic[a])
      throw NumericalError(fmt::format("box deformation along open axis {}: only a periodic "
                                       "axis deforms with the cell",
                                       "xyz"[a]));
  }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wl = walls[w];
    if (std::abs(norm(wl.normal) - 1) > 1e-12)
      throw NumericalError(fmt::format("wall {}: normal must be a unit vector", w));
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a] && wl.normal[a] != 0)
        throw NumericalError(fmt::format("wall {} and the periodic cell are incompatible: its "
                                         "normal has a component along periodic axis {}",
                                         w, "xyz"[a]));
    if (!(wl.kn > 0)) throw NumericalError(fmt::format("wall {}: kn must be > 0", w));
    if (wl.servo) {
      if (wl.target < 0)
        throw NumericalError(fmt::format("wall {}: servo target {:g} Pa is tensile; a wall "
                                         "cannot pull (targets must be >= 0)",
                                         w, wl.target));
      if (!(wl.v_max > 0) || !(wl.area > 0) || !(wl.alpha > 0 && wl.alpha <= 1))
        throw NumericalError(fmt::format("wall {}: servo needs v_max > 0, area > 0 and "
                                         "0 < alpha <= 1",
                                         w));
    }
  }
}

} // namespace clastic::dem
