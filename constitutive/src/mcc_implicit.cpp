// Fully implicit closest-point return of MCC in invariants (Borja & Lee 1990; Borja 1991).
//
// Elastic predictor with the whole increment; if f_trial > 0, solve for x = (u1, dgamma)
//     r1 = E_v - u1 - dgamma M^2 (2p - pc) = 0     (volumetric flow rule, d eps_v^p = dg f_p)
//     g  = sqrt((p - pc/2)^2 + q^2 / M^2) - pc/2 = 0 (consistency at the end of the step)
// with the deviatoric flow already solved in closed form (q = rho q_trial, mcc_detail.hpp).
// g = 0 is the surface f = q^2 - M^2 p (pc - p) = 0 written as a distance from the ellipse
// centre: of degree one in stress instead of two, it keeps Newton's full steps acceptable from
// trial states far outside (dry side, huge increments), where f's curvature forced line-search
// cuts of 1/16 and more.
//
// Globalisation. Fast path: 2x2 Newton with backtracking (Armijo on the normalised residual),
// accepted while the steps stay long (alpha >= 1/4). Where they do not (strongly curved
// returns: dry side near the origin, huge increments), the nested safeguarded Newton: for a
// given dgamma, r1 is strictly decreasing in u1 (dr1/du1 = -1 - dg M^2 (2 dp/du1 - dpc/du1) < 0),
// so u1(dgamma) is a bracketed scalar root; the outer g(u1(dg), dg) = 0 is bracketed by
// dg = 0 (g > 0, the trial) and a dg where g < 0 (q -> 0, p -> pc/2 as dg grows). Both use
// Newton steps inside the bracket and bisection otherwise, so they cannot diverge; all counts
// are bounded (max_iterations outer). The consistent
// tangent follows from the implicit function theorem, dx/dy = -J^-1 dR/dy (Borja 1991), with
// all partials carried by dual numbers (mcc_kernel.cpp).
#include "mcc_detail.hpp"

#include <algorithm>
#include <limits>

namespace clastic::constitutive::detail {

namespace {

using Mat2 = Eigen::Matrix2d;
using Mat23 = Eigen::Matrix<double, 2, 3>;

/// Inverse of a 2x2 matrix with determinant det (non-zero, checked by the caller).
Mat2 inverse2(const Mat2& J, double det) {
  Mat2 inv;
  inv << J(1, 1), -J(0, 1), -J(1, 0), J(0, 0);
  return inv / det;
}

StepResult cut(const MaterialState& start, const char* why, double factor) {
  StepResult r;
  r.status = StepStatus::Cut;
  r.cut_factor = factor;
  r.reason = why;
  r.state = start;
  return r;
}

} // namespace

namespace {

/// Bracketed Newton for a scalar root: f(xn) < 0 < f(xp) (either order). Newton steps that stay
/// strictly inside the bracket are taken, bisection otherwise. fn(x, df) returns f(x) and df.
template <class F>
double bracketed_newton(F&& fn, double xn, double xp, double x, int max_it, double x_tol,
                        bool& ok) {
  ok = false;
  for (int k = 0; k < max_it; ++k) {
    double df = 0;
    const double f = fn(x, df);
    if (!std::isfinite(f)) { // only at the far end of a bracket: treat as that end's sign
      xp = x;
      x = 0.5 * (xn + xp);
      continue;
    }
    if (f == 0.0) {
      ok = true;
      return x;
    }
    (f < 0.0 ? xn : xp) = x;
    double next = x - f / df;
    const double lo = std::min(xn, xp), hi = std::max(xn, xp);
    if (!std::isfinite(next) || next <= lo || next >= hi) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= x_tol || hi - lo <= x_tol) {
      ok = true;
      return next;
    }
    x = next;
  }
  return x;
}

} // namespace

StepResult implicit_step(const MccParameters& par, const StepOptions& opt,
                         const MaterialState& start, double p_start, const Vec6& d_eps) {
  const Frame fr = make_frame(par, start, p_start, d_eps);
  // The trial with all partials: it is the elastic tangent when the step is elastic (the
  // common case in an FE solve), and seeds Newton otherwise.
  const Eval trial5 = evaluate(fr, fr.E_v, 0.0);
  if (!trial5.finite) return cut(start, "implicit: elastic predictor overflows", 0.5);

  StepResult res;
  if (trial5.f.v <= 0.0) {
    elastic_step(fr, start, res.state, &res.tangent, &trial5);
    return res;
  }
  Eval2 ev = reduce(trial5);

  // Residual scales: strain for r1 (the increment, plus round-off of the totals it subtracts),
  // pc for g. Newton itself is invariant to them; the line search and the test are not.
  const double M2 = fr.M2y; // the yield ellipse's M_yield^2 (M^2 for MCC)
  const double e_scale = std::max(d_eps.cwiseAbs().maxCoeff(), 1e-300);
  const double e_round = 1e-15 * (std::abs(fr.E_v) + std::abs(fr.E_v0) + e_scale);
  const double g_norm = 1.0 / fr.pc_n;
  const auto merit = [&](const Eval2& e) {
    const double a = e.r1.v / e_scale, b = e.g.v * g_norm;
    return a * a + b * b;
  };
  // The test is on f, the stated tolerance: |f| / (M pc)^2 = |g| (g + pc) / pc^2 ~ |g| / pc.
  const auto converged = [&](const auto& e) {
    return std::abs(e.r1.v) <= opt.tolerance * e_scale + e_round &&
           std::abs(e.f.v) <= opt.tolerance * M2 * e.pc.v * e.pc.v;
  };

  double u1 = fr.E_v, dg = 0.0;
  Mat2 J;
  bool ok = false;
  int it = 0;
  // Fast path: Newton on (r1, g) with short backtracking.
  for (it = 1; it <= opt.max_iterations; ++it) {
    J << ev.r1.d[kU1], ev.r1.d[kDG], ev.g.d[kU1], ev.g.d[kDG];
    const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) break;
    const Eigen::Vector2d delta = -inverse2(J, det) * Eigen::Vector2d(ev.r1.v, ev.g.v);
    const double m0 = merit(ev);
    bool accepted = false;
    for (double alpha = 1.0; alpha >= 0.25; alpha *= 0.5) {
      const Eval2 trial = evaluate2(fr, u1 + alpha * delta[0], dg + alpha * delta[1]);
      if (trial.finite && merit(trial) <= (1.0 - 2e-4 * alpha) * m0) {
        u1 += alpha * delta[0];
        dg += alpha * delta[1];
        ev = trial;
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    if (converged(ev)) {
      ok = true;
      break;
    }
  }

  if (!ok) {
    // Nested safeguarded Newton (see the header comment).
    const double v_bar = fr.v_n * (std::abs(fr.t) > 0 ? -std::expm1(-fr.t) / fr.t : 1.0);
    const double k_el = fr.hyper ? par.kappa_star : fr.kap / v_bar;
    const double du_max = 50.0 * std::min(k_el, (fr.lam - fr.kap) / v_bar);
    const double x_tol = 1e-3 * opt.tolerance * e_scale + e_round;
    double u_warm = fr.E_v;
    int n_eval = 0;
    // u1(dgamma): r1 decreasing in u1; bracket from the warm start outwards.
    const auto solve_u1 = [&](double dgv, bool& good) {
      const Eval2 e0 = evaluate2(fr, u_warm, dgv);
      ++n_eval;
      const double sgn = e0.r1.v > 0 ? 1.0 : -1.0; // the root lies at larger u1 if r1 > 0
      double step = std::max(1e-3 * e_scale, 1e-12), other = u_warm;
      bool found = e0.r1.v == 0.0;
      while (!found && step <= du_max) {
        other = u_warm + sgn * step;
        const Eval2 e1 = evaluate2(fr, other, dgv);
        ++n_eval;
        if (!e1.finite || (e1.r1.v > 0) != (e0.r1.v > 0))
          found = true;
        else
          step *= 4.0;
      }
      if (!found) {
        good = false;
        return u_warm;
      }
      const double xn = sgn > 0 ? other : u_warm, xp = sgn > 0 ? u_warm : other;
      const double x = bracketed_newton(
          [&](double xu, double& d) {
            const Eval2 e = evaluate2(fr, xu, dgv);
            ++n_eval;
            d = e.r1.d[kU1];
            return e.finite ? e.r1.v : std::numeric_limits<double>::quiet_NaN();
          },
          xn, xp, u_warm, 200, x_tol, good);
      return x;
    };
    // G(dgamma) = g(u1(dgamma), dgamma), dG/ddg = g_dg - g_u1 r1_dg / r1_u1.
    bool inner_ok = true;
    const auto G = [&](double dgv, double& dG) {
      bool good = false;
      const double u = solve_u1(dgv, good);
      inner_ok = inner_ok && good;
      u_warm = u;
      const Eval2 e = evaluate2(fr, u, dgv);
      ++n_eval;
      dG = e.g.d[kDG] - e.g.d[kU1] * e.r1.d[kDG] / e.r1.d[kU1];
      return e.g.v;
    };
    double dG0 = 0;
    const double G0 = G(0.0, dG0);
    double hi = dG0 < 0 ? -G0 / dG0 : 1.0 / (M2 * fr.pc_n);
    double dGh = 0;
    for (int k = 0; k < 60 && G(hi, dGh) > 0.0; ++k)
      hi *= 4.0;
    u_warm = fr.E_v;
    bool outer_ok = false;
    dg = bracketed_newton(G, hi, 0.0, 0.5 * hi, opt.max_iterations * 4, 1e-3 * opt.tolerance * hi,
                          outer_ok);
    bool good = false;
    u1 = solve_u1(dg, good);
    ev = evaluate2(fr, u1, dg);
    ok = outer_ok && good && inner_ok && ev.finite && converged(ev);
    it += n_eval;
  }
  res.iterations = it;
  if (!ok) return cut(start, "implicit: local Newton did not converge", 0.5);
  if (dg < 0.0) return cut(start, "implicit: negative plastic multiplier", 0.5);

  // Consistent tangent at the solution: J and dR/dy from one evaluation with all 5 partials.
  const Eval e5 = evaluate(fr, u1, dg);
  J << e5.r1.d[kU1], e5.r1.d[kDG], e5.g.d[kU1], e5.g.d[kDG];
  Mat23 Ry;
  Ry << e5.r1.d[kT], e5.r1.d[kB], e5.r1.d[kC], e5.g.d[kT], e5.g.d[kB], e5.g.d[kC];
  const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
  if (!(std::abs(det) > 0.0)) return cut(start, "implicit: singular local Jacobian", 0.5);
  const Mat23 dxdy = -inverse2(J, det) * Ry;
  Vec6 stress;
  assemble(fr, e5, dxdy, stress, &res.tangent);
  res.state = end_state(fr, start, e5, u1, dg, stress);
  res.plastic = true;
  return res;
}

} // namespace clastic::constitutive::detail
