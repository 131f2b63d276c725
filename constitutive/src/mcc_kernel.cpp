// The closed-form pieces of one MCC strain increment (docs/constitutive.md, "Implicit return").
//
// Volumetric split with an exact v - ln p bookkeeping. Over a step v goes from v_n to
// v_n exp(-t), t = d eps_v (material.hpp). Both logarithmic laws
//     d ln p  = v d eps_v^e / kappa         (hypoelastic swelling line)
//     d ln pc = v d eps_v^p / (lambda - kappa)   (hardening)
// are integrated with the secant specific volume v_bar = (v_n - v_{n+1}) / t = v_n psi(t),
// psi(t) = (1 - e^-t)/t, so that kappa ln(p/p_n) + (lambda - kappa) ln(pc/pc_n) = v_n - v_{n+1}
// holds exactly for any step size: isotropic normal compression and unload-reload are straight
// in v - ln p exactly (Borja 1991's closed form p = p_n exp(d eps_v^e / kappa_tilde) with
// kappa_tilde = kappa / v_bar).
#include "mcc_detail.hpp"

namespace clastic::constitutive::detail {

Frame make_frame(const MccParameters& par, const MaterialState& start, double p_start,
                 const Vec6& d_eps) {
  Frame fr;
  fr.par = &par;
  fr.hyper = par.elasticity == Elasticity::Hyperelastic;
  fr.log_e = par.compression == Compression::LnELnP;
  const double My = yield_ratio(par);
  fr.assoc = My == par.M;
  fr.M2y = My * My;
  fr.M2g = par.M * par.M;
  fr.kap = kappa_of(par);
  fr.lam = lambda_of(par);
  fr.v_n = start.v;
  fr.p_n = p_start;
  fr.pc_n = std::max(pc_of(start), par.pc_floor);
  fr.d_eps = d_eps;
  fr.t = d_eps[0] + d_eps[1] + d_eps[2];
  const Vec6 de = strain_deviator_tensor(d_eps);
  if (fr.hyper) {
    fr.E_v0 = start.eps_e[0] + start.eps_e[1] + start.eps_e[2];
    fr.S0.setZero();
    fr.D = strain_deviator_tensor(start.eps_e) + de;
  } else {
    fr.E_v0 = 0;
    fr.S0 = stress_deviator(start.stress);
    fr.D = de;
  }
  fr.A = contract(fr.S0, fr.S0);
  fr.B = contract(fr.S0, fr.D);
  fr.C = contract(fr.D, fr.D);
  fr.E_v = fr.E_v0 + fr.t;
  return fr;
}

template <int N> EvalT<N> evaluate_t(const Frame& fr, double u1v, double dgv) {
  using D = Dual<N>;
  const MccParameters& P = *fr.par;
  const D u1 = D::variable(u1v, kU1);
  const D dg = D::variable(dgv, kDG);
  // The drivers are variables only when the tangent is wanted (N = 5).
  const auto driver = [](double x, [[maybe_unused]] int i) {
    if constexpr (N == 5)
      return D::variable(x, i);
    else
      return D::constant(x);
  };
  const D t = driver(fr.t, kT);
  const D B = driver(fr.B, kB);
  const D C = driver(fr.C, kC);
  D vbar;
  if (fr.log_e) {
    double w = 0, dw = 0;
    secant_log_void_factor(fr.v_n, fr.t, w, dw); // NaN when the voids would close: not finite
    vbar = t.chain(w, dw);
  } else {
    double psi = 1, dpsi = 0;
    secant_volume_factor(fr.t, psi, dpsi);
    vbar = t.chain(fr.v_n * psi, fr.v_n * dpsi);
  }
  const D Ev = fr.E_v0 + t;

  EvalT<N> ev;
  D pbar; // hyperelastic only
  if (fr.hyper) {
    // Houlsby (1985) potential psi = p_bar (kappa* + 1.5 g eps_q^e^2), p_bar = p_ref e^(u1/k*):
    // p = p_bar (1 + 1.5 g eps_q^e^2 / kappa*), q = 3 g p_bar eps_q^e, so G* = g p_bar.
    pbar = P.p_ref * exp((1.0 / P.kappa_star) * u1);
    ev.G = P.g_ratio * pbar;
  } else {
    // p = p_n exp(v_bar u1 / kappa) (closed form of K = v p / kappa).
    const D X = (1.0 / fr.kap) * (vbar * u1);
    ev.p = fr.p_n * exp(X);
    if (P.elasticity == Elasticity::ConstantPoisson) {
      // Secant moduli: K_bar = (p - p_n) / u1 and G_bar = c K_bar with the constant-Poisson
      // ratio c = 3 (1 - 2 nu) / (2 (1 + nu)), so every step keeps the ratio exactly.
      double phi = 1, dphi = 0;
      expm1_ratio(X.v, phi, dphi);
      const double c = 3.0 * (1.0 - 2.0 * P.nu) / (2.0 * (1.0 + P.nu));
      ev.G = (c * fr.p_n / fr.kap) * (vbar * X.chain(phi, dphi));
    } else {
      ev.G = D::constant(P.G);
    }
  }
  // Radial return (Borja & Lee 1990): s = rho s_trial, rho = 1 / (1 + 6 G* dgamma), from
  // d e^p = 3 dgamma s (associated flow, df/ds = 3 s) and s = s_trial - 2 G* d e^p.
  ev.rho = D::constant(1.0) / (1.0 + 6.0 * (ev.G * dg));
  const D Q = 1.5 * (D::constant(fr.A) + 4.0 * (ev.G * B) + 4.0 * (ev.G * (ev.G * C)));
  if (fr.hyper) ev.p = pbar * (1.0 + (P.g_ratio / P.kappa_star) * (ev.rho * (ev.rho * C)));
  // Hardening d ln pc = v d eps_v^p / (lambda - kappa), d eps_v^p = E_v - u1; floored.
  ev.pc = fr.pc_n * exp((1.0 / (fr.lam - fr.kap)) * (vbar * (Ev - u1)));
  if (ev.pc.v < P.pc_floor) {
    ev.pc = D::constant(P.pc_floor);
    ev.pc_floored = true;
  }
  ev.q2 = ev.rho * (ev.rho * Q);
  const double M2 = fr.M2y;
  if (fr.assoc)
    ev.r1 = Ev - u1 - M2 * (dg * (2.0 * ev.p - ev.pc));
  else // the potential g = q^2 - M^2 p (p_g - p) through the stress: g_p = M^2 p - q^2 / p
    ev.r1 = Ev - u1 - dg * (fr.M2g * ev.p - ev.q2 / ev.p);
  ev.f = ev.q2 - M2 * (ev.p * (ev.pc - ev.p));
  const D dp = ev.p - 0.5 * ev.pc;
  ev.g = sqrt(dp * dp + (1.0 / M2) * ev.q2) - 0.5 * ev.pc;
  ev.finite = std::isfinite(ev.p.v) && std::isfinite(ev.pc.v) && std::isfinite(ev.G.v) &&
              std::isfinite(ev.q2.v) && std::isfinite(ev.r1.v) && std::isfinite(ev.f.v) &&
              std::isfinite(ev.g.v) && 1.0 + 6.0 * ev.G.v * dgv > 0.0;
  for (int i = 0; i < N && ev.finite; ++i)
    ev.finite = std::isfinite(ev.r1.d[i]) && std::isfinite(ev.g.d[i]);
  return ev;
}

template EvalT<2> evaluate_t<2>(const Frame&, double, double);
template EvalT<5> evaluate_t<5>(const Frame&, double, double);

void assemble(const Frame& fr, const Eval& ev, const Eigen::Matrix<double, 2, 3>& dxdy,
              Vec6& stress, Mat6* tangent) {
  const Vec6 m = unit_m();
  const Vec6 T = fr.S0 + 2.0 * ev.G.v * fr.D;
  stress = ev.p.v * m + ev.rho.v * T;
  if (tangent == nullptr) return;
  // d(t, B, C) / d eps as rows against an engineering strain: m, S0, 2 D (S0 and D deviatoric).
  const Vec6 Y1 = fr.S0;
  const Vec6 Y2 = 2.0 * fr.D;
  const auto grad = [&](const D5& g) -> Vec6 {
    double gy[3];
    for (int k = 0; k < 3; ++k)
      gy[k] = g.d[2 + k] + g.d[kU1] * dxdy(0, k) + g.d[kDG] * dxdy(1, k);
    return gy[0] * m + gy[1] * Y1 + gy[2] * Y2;
  };
  // sigma = p m + rho (S0 + 2 G* D): differentiate each factor.
  *tangent = m * grad(ev.p).transpose() + T * grad(ev.rho).transpose() +
             (2.0 * ev.rho.v) * fr.D * grad(ev.G).transpose() +
             (2.0 * ev.rho.v * ev.G.v) * deviatoric_projector();
}

MaterialState end_state(const Frame& fr, const MaterialState& start, const Eval& ev, double u1,
                        double dgamma, const Vec6& stress) {
  MaterialState s = start;
  s.stress = stress;
  pc_of(s) = ev.pc.v;
  s.v = start.v * std::exp(-fr.t);
  const Vec6 m = unit_m();
  if (fr.hyper) {
    // eps_e = u1/3 m + rho D (the elastic deviator is the trial one scaled by rho).
    const Vec6 ee = (u1 / 3.0) * m + to_engineering(ev.rho.v * fr.D);
    s.eps_p = start.eps_p + fr.d_eps - (ee - start.eps_e);
    s.eps_e = ee;
  } else {
    const Vec6 dep =
        ((fr.E_v - u1) / 3.0) * m + (3.0 * dgamma) * to_engineering(stress_deviator(stress));
    s.eps_p = start.eps_p + dep;
    s.eps_e = start.eps_e + fr.d_eps - dep;
  }
  return s;
}

void elastic_step(const Frame& fr, const MaterialState& start, MaterialState& out, Mat6* tangent,
                  const Eval* trial) {
  const Eval ev = trial != nullptr ? *trial : evaluate(fr, fr.E_v, 0.0);
  Eigen::Matrix<double, 2, 3> dxdy = Eigen::Matrix<double, 2, 3>::Zero();
  dxdy(0, 0) = 1.0; // u1 = E_v0 + t
  Vec6 stress;
  assemble(fr, ev, dxdy, stress, tangent);
  out = end_state(fr, start, ev, fr.E_v, 0.0, stress);
}

Vec6 houlsby_stress(const MccParameters& par, const Vec6& eps_e) {
  const double ev = eps_e[0] + eps_e[1] + eps_e[2];
  const Vec6 e = strain_deviator_tensor(eps_e);
  const double pbar = par.p_ref * std::exp(ev / par.kappa_star);
  const double p = pbar * (1.0 + par.g_ratio / par.kappa_star * contract(e, e));
  return p * unit_m() + (2.0 * par.g_ratio * pbar) * e;
}

} // namespace clastic::constitutive::detail
