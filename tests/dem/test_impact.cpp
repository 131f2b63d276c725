// Two-ball normal impact against the closed form of the linear spring-dashpot
// (e.g. Schafer, Dippel & Wolf 1996; Chung & Ooi 2011, test 1): with the overlap delta,
//   m_eff delta'' + m_eff gamma_n delta' + kn delta = 0,  omega0^2 = kn / m_eff,
//   contact duration t_c = pi / sqrt(omega0^2 - gamma_n^2 / 4),
//   restitution e = exp(-gamma_n t_c / 2)   (contact ends when delta returns to zero: no clamp).
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/engine/system.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace clastic::dem;

namespace {

struct Impact {
  double duration = 0, restitution = 0;
};

// Balls of radius r approach along x at +-v0/2. The overlap is sampled every step and the
// start and end of contact found by linear interpolation of the overlap between steps.
Impact run_impact(double kn, double gamma_n, double r_i, double r_j, double dt) {
  System s;
  s.balls.add(0, {0, 0, 0}, r_i, 2500.0, {0.05, 0, 0});
  s.balls.add(1, {r_i + r_j + 1e-6, 0, 0}, r_j, 2000.0, {-0.05, 0, 0});
  s.set_contact_law({kn, 0, gamma_n, 0, 0});
  s.set_time_step(dt);
  s.set_skin(0.2 * r_i);
  s.init();
  auto overlap = [&] { return r_i + r_j - norm(s.balls.x[1] - s.balls.x[0]); };
  double t_start = -1, t_end = -1, prev = overlap();
  const double v_before = s.balls.v[0].x - s.balls.v[1].x;
  for (int k = 0; k < 200000 && t_end < 0; ++k) {
    s.step();
    const double now = overlap();
    if (prev <= 0 && now > 0) t_start = s.time() - dt * now / (now - prev);
    if (prev > 0 && now <= 0) t_end = s.time() - dt * now / (now - prev);
    prev = now;
  }
  s.run(10);
  const double v_after = s.balls.v[0].x - s.balls.v[1].x;
  return {t_end - t_start, -v_after / v_before};
}

double meff(double ri, double rj) {
  const double mi = 2500.0 * 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
  const double mj = 2000.0 * 4.0 / 3.0 * std::numbers::pi * rj * rj * rj;
  return mi * mj / (mi + mj);
}

} // namespace

TEST(Impact, UndampedDurationIsHalfPeriodAndRestitutionIsOne) {
  const double kn = 2000, ri = 0.5e-3, rj = 0.4e-3;
  const double tc = std::numbers::pi * std::sqrt(meff(ri, rj) / kn);
  const auto res = run_impact(kn, 0, ri, rj, tc / 2000);
  // Velocity Verlet's phase error for a harmonic oscillator is (omega dt)^2 / 24 ~ 1e-7, the
  // linear interpolation of the crossings O((omega dt)^2) ~ 2.5e-6 of t_c: 1e-5 bounds both.
  EXPECT_NEAR(res.duration / tc, 1.0, 1e-5);
  // Verlet is symplectic: the rebound speed equals the approach speed to the same order.
  EXPECT_NEAR(res.restitution, 1.0, 1e-5);
}

TEST(Impact, DampedRestitutionAndDurationConvergeToTheClosedForm) {
  // Velocity Verlet is first order in gamma_n dt once forces depend on velocity: the dashpot
  // sees the half-step velocity, and at the end of contact the dashpot force (no clamp) jumps
  // to zero within a step, which moves the impulse by up to m_eff gamma v dt. Both terms are
  // O(gamma dt) with a coefficient of order one, the second erratic in dt (where the crossing
  // falls inside a step). So the test asks for |error| < 2 gamma dt at dt = t_c / 20000, and
  // for convergence: the error at t_c / 20000 is at least 5x smaller than at t_c / 2000.
  const double kn = 2000, ri = 0.5e-3, rj = 0.4e-3;
  const double w0 = std::sqrt(kn / meff(ri, rj));
  for (double zeta : {0.05, 0.2, 0.5}) {
    const double gamma = 2 * zeta * w0;
    const double tc = std::numbers::pi / std::sqrt(w0 * w0 - 0.25 * gamma * gamma);
    const double e = std::exp(-0.5 * gamma * tc);
    const auto coarse = run_impact(kn, gamma, ri, rj, tc / 2000);
    const auto fine = run_impact(kn, gamma, ri, rj, tc / 20000);
    const double gdt = gamma * tc / 20000;
    EXPECT_LT(std::abs(fine.restitution / e - 1), 2 * gdt) << "zeta " << zeta;
    EXPECT_LT(std::abs(fine.duration / tc - 1), 2 * gdt) << "zeta " << zeta;
    EXPECT_LT(std::abs(fine.restitution / e - 1), 0.2 * std::abs(coarse.restitution / e - 1))
        << "zeta " << zeta << ": restitution does not converge";
  }
}
