// Fully implicit closest-point return of MCC in invariants (Borja & Lee 1990; Borja 1991).
//
// Elastic predictor with the whole increment; if f_trial > 0, solve for x = (u1, dgamma)
//     r1 = E_v - u1 - dgamma M^2 (2p - pc) = 0     (volumetric flow rule, d eps_v^p = dg f_p)
//     f  = rho^2 q_trial^2 - M^2 p (pc - p) = 0     (consistency at the end of the step)
// with the deviatoric flow already solved in closed form (rho, mcc_detail.hpp). Newton with a
// backtracking line search on the normalised residual; bounded iterations. The consistent
// tangent follows from the implicit function theorem, dx/dy = -J^-1 dR/dy (Borja 1991), with
// all partials carried by dual numbers (mcc_kernel.cpp).
#include "mcc_detail.hpp"

#include <algorithm>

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

StepResult implicit_step(const MccParameters& par, const StepOptions& opt,
                         const MaterialState& start, double p_start, const Vec6& d_eps) {
  const Frame fr = make_frame(par, start, p_start, d_eps);
  Eval ev = evaluate(fr, fr.E_v, 0.0);
  if (!ev.finite) return cut(start, "implicit: elastic predictor overflows", 0.5);

  StepResult res;
  if (ev.f.v <= 0.0) {
    elastic_step(fr, start, res.state, &res.tangent);
    return res;
  }

  // Residual scales: strain for r1 (the increment, plus round-off of the totals it subtracts),
  // (M pc)^2 for f. Newton itself is invariant to them; the line search and the test are not.
  const double M2 = par.M * par.M;
  const double e_scale = std::max(d_eps.cwiseAbs().maxCoeff(), 1e-300);
  const double e_round = 1e-15 * (std::abs(fr.E_v) + std::abs(fr.E_v0) + e_scale);
  const double f_norm = 1.0 / (M2 * fr.pc_n * fr.pc_n);
  const auto merit = [&](const Eval& e) {
    const double a = e.r1.v / e_scale, b = e.f.v * f_norm;
    return a * a + b * b;
  };
  const auto converged = [&](const Eval& e) {
    return std::abs(e.r1.v) <= opt.tolerance * e_scale + e_round &&
           std::abs(e.f.v) <= opt.tolerance * M2 * e.pc.v * e.pc.v;
  };

  double u1 = fr.E_v, dg = 0.0;
  Mat2 J;
  bool ok = false;
  int it = 0;
  for (it = 1; it <= opt.max_iterations; ++it) {
    J << ev.r1.d[kU1], ev.r1.d[kDG], ev.f.d[kU1], ev.f.d[kDG];
    const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) break;
    const Eigen::Vector2d delta = -inverse2(J, det) * Eigen::Vector2d(ev.r1.v, ev.f.v);
    // Backtracking (Armijo on |R|^2, whose Newton slope is -2 |R|^2): halve until the merit
    // decreases and the trial point is admissible (finite, 1 + 6 G dgamma > 0).
    const double m0 = merit(ev);
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      const Eval trial = evaluate(fr, u1 + alpha * delta[0], dg + alpha * delta[1]);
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
  res.iterations = it;
  if (!ok) return cut(start, "implicit: local Newton did not converge", 0.5);
  if (dg < 0.0) return cut(start, "implicit: negative plastic multiplier", 0.5);

  // Consistent tangent at the solution: J and dR/dy from the last evaluation.
  J << ev.r1.d[kU1], ev.r1.d[kDG], ev.f.d[kU1], ev.f.d[kDG];
  Mat23 Ry;
  Ry << ev.r1.d[kT], ev.r1.d[kB], ev.r1.d[kC], ev.f.d[kT], ev.f.d[kB], ev.f.d[kC];
  const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
  if (!(std::abs(det) > 0.0)) return cut(start, "implicit: singular local Jacobian", 0.5);
  const Mat23 dxdy = -inverse2(J, det) * Ry;
  Vec6 stress;
  assemble(fr, ev, dxdy, stress, &res.tangent);
  res.state = end_state(fr, start, ev, u1, dg, stress);
  res.plastic = true;
  return res;
}

} // namespace clastic::constitutive::detail
