// Internal to the MCC integrators (not installed): Voigt helpers, a small forward-mode dual
// number, and the closed-form elastic/plastic "frame" of one strain increment that the implicit
// return, the elastic predictor of the explicit integrator and mcc_elastic_tangent share.
//
// Notation (docs/constitutive.md): stress-like Voigt vectors hold tensor components; strain-like
// Voigt vectors hold engineering shear. a:b of two stress-like vectors is a^T W b with
// W = diag(1,1,1,2,2,2); a stress-like vector dotted with a strain-like one is a plain dot.
#pragma once

#include "clastic/constitutive/mcc.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace clastic::constitutive::detail {

// ---------------------------------------------------------------------------------- Voigt --
inline Vec6 unit_m() {
  return (Vec6() << 1, 1, 1, 0, 0, 0).finished();
}

/// Deviator of a stress-like vector (tensor components).
inline Vec6 stress_deviator(const Vec6& s) {
  Vec6 d = s;
  const double p = (s[0] + s[1] + s[2]) / 3.0;
  d[0] -= p;
  d[1] -= p;
  d[2] -= p;
  return d;
}

/// Deviatoric tensor components of an engineering strain: normal e_i - eps_v/3, shear gamma/2.
inline Vec6 strain_deviator_tensor(const Vec6& e) {
  Vec6 d;
  const double ev = (e[0] + e[1] + e[2]) / 3.0;
  d << e[0] - ev, e[1] - ev, e[2] - ev, 0.5 * e[3], 0.5 * e[4], 0.5 * e[5];
  return d;
}

/// a : b for two stress-like (tensor-component) vectors.
inline double contract(const Vec6& a, const Vec6& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5]);
}

/// Tensor components -> engineering (strain-like) vector: shear doubled (multiply by W).
inline Vec6 to_engineering(const Vec6& t) {
  Vec6 e = t;
  e[3] *= 2.0;
  e[4] *= 2.0;
  e[5] *= 2.0;
  return e;
}

/// Pd: engineering strain increment -> deviatoric tensor components, Pd = W^-1 (I - m m^T / 3).
inline Mat6 deviatoric_projector() {
  Mat6 P = Mat6::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      P(i, j) = (i == j ? 1.0 : 0.0) - 1.0 / 3.0;
  P(3, 3) = P(4, 4) = P(5, 5) = 0.5;
  return P;
}

// ----------------------------------------------------------------------------- Dual numbers --
// Forward-mode dual with N partials. The implicit return has 2 unknowns (u1, dgamma) and 3
// strain-dependent drivers (d eps_v, B, C); carrying the 5 partials through one residual code
// path gives both the Newton Jacobian and the consistent tangent, so the two cannot drift apart.
template <int N> struct Dual {
  double v = 0;
  std::array<double, N> d{};
  static Dual constant(double x) {
    Dual r;
    r.v = x;
    return r;
  }
  static Dual variable(double x, int i) {
    Dual r;
    r.v = x;
    r.d[static_cast<std::size_t>(i)] = 1;
    return r;
  }
  /// g(x) given g and g' at x (chain rule).
  [[nodiscard]] Dual chain(double g, double dg) const {
    Dual r;
    r.v = g;
    for (int i = 0; i < N; ++i)
      r.d[i] = dg * d[i];
    return r;
  }
};

template <int N> Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a.v + b.v;
  for (int i = 0; i < N; ++i)
    r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <int N> Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a.v - b.v;
  for (int i = 0; i < N; ++i)
    r.d[i] = a.d[i] - b.d[i];
  return r;
}
template <int N> Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a.v * b.v;
  for (int i = 0; i < N; ++i)
    r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
template <int N> Dual<N> operator*(double c, const Dual<N>& a) {
  Dual<N> r;
  r.v = c * a.v;
  for (int i = 0; i < N; ++i)
    r.d[i] = c * a.d[i];
  return r;
}
template <int N> Dual<N> operator+(double c, const Dual<N>& a) {
  Dual<N> r = a;
  r.v += c;
  return r;
}
template <int N> Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r;
  r.v = a.v / b.v;
  const double ib = 1.0 / b.v;
  for (int i = 0; i < N; ++i)
    r.d[i] = (a.d[i] - r.v * b.d[i]) * ib;
  return r;
}
template <int N> Dual<N> exp(const Dual<N>& a) {
  const double e = std::exp(a.v);
  return a.chain(e, e);
}
/// At a.v = 0 the derivative is taken as 0: sqrt is used only on sums of squares (the distance
/// to the ellipse centre), whose own derivative vanishes there, and 0 * inf would give NaN.
/// The state at the ellipse centre (p = pc / 2, q = 0) is deep inside the surface, so the
/// value of this subgradient never steers a return.
template <int N> Dual<N> sqrt(const Dual<N>& a) {
  const double r = std::sqrt(a.v);
  return a.chain(r, r > 0.0 ? 0.5 / r : 0.0);
}

/// psi(t) = (1 - e^-t) / t and psi'(t): the secant specific volume over a step is v_n psi(d eps_v)
/// (see Frame). Series below |t| = 1e-3 where the closed form cancels (truncation < 1e-14).
inline void secant_volume_factor(double t, double& psi, double& dpsi) {
  if (std::abs(t) < 1e-3) {
    psi = 1 - t / 2 + t * t / 6 - t * t * t / 24 + t * t * t * t / 120;
    dpsi = -0.5 + t / 3 - t * t / 8 + t * t * t / 30 - t * t * t * t / 144;
    return;
  }
  const double em = std::exp(-t);
  psi = -std::expm1(-t) / t;
  dpsi = (em * (1 + t) - 1) / (t * t);
}

/// w(t) = (ln e_n - ln e_{n+1}) / t and w'(t), e_{n+1} = v_n e^-t - 1: the secant v / e over a
/// step of the ln e - ln p law (Compression::LnELnP), in place of v_bar, so that
/// kappa_e ln(p / p_n) + (lambda_e - kappa_e) ln(pc / pc_n) = ln e_n - ln e_{n+1} for any step.
/// With A = v_n e^-t, E = A - 1, L(t) = ln e_n - ln E: L' = A / E, L'' = A / E^2,
/// L''' = A (A + 1) / E^3, L'''' = A (A^2 + 4 A + 1) / E^4; the series below |t| = 1e-4, where
/// (L' t - L) / t^2 cancels. False (w NaN) when the step would close the voids (e_{n+1} <= 0).
inline bool secant_log_void_factor(double v_n, double t, double& w, double& dw) {
  const double e_n = v_n - 1.0;
  if (std::abs(t) < 1e-4) {
    const double A = v_n, E = e_n;
    const double L1 = A / E, L2 = A / (E * E), L3 = A * (A + 1) / (E * E * E),
                 L4 = A * (A * A + 4 * A + 1) / (E * E * E * E);
    w = L1 + L2 * t / 2 + L3 * t * t / 6 + L4 * t * t * t / 24;
    dw = L2 / 2 + L3 * t / 3 + L4 * t * t / 8;
    return e_n > 0.0;
  }
  const double x = v_n * std::expm1(-t) / e_n; // e_{n+1} / e_n - 1
  if (!(x > -1.0) || !(e_n > 0.0)) {
    w = dw = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  const double L = -std::log1p(x);
  const double A = v_n * std::exp(-t);
  w = L / t;
  dw = (A / (A - 1.0) * t - L) / (t * t);
  return true;
}

/// phi(x) = (e^x - 1) / x and phi'(x): the secant bulk modulus of the exponential law is
/// K_bar = p_n (v_bar / kappa) phi(v_bar d eps_v^e / kappa). Series below |x| = 1e-3.
inline void expm1_ratio(double x, double& phi, double& dphi) {
  if (std::abs(x) < 1e-3) {
    phi = 1 + x / 2 + x * x / 6 + x * x * x / 24 + x * x * x * x / 120;
    dphi = 0.5 + x / 3 + x * x / 8 + x * x * x / 30 + x * x * x * x / 144;
    return;
  }
  const double e = std::exp(x);
  phi = std::expm1(x) / x;
  dphi = (x * e - std::expm1(x)) / (x * x);
}

// ------------------------------------------------------------------------- Increment frame --
using D5 = Dual<5>;
enum Var { kU1 = 0, kDG = 1, kT = 2, kB = 3, kC = 4 };

/// Everything about one strain increment that does not depend on the return-mapping unknowns.
///
/// Unknowns x = (u1, dgamma): u1 is the elastic volumetric strain increment (hypoelastic) or the
/// total elastic volumetric strain (hyperelastic); dgamma >= 0 the plastic multiplier.
/// Drivers y = (t, B, C), functions of the strain increment: t = d eps_v, B = S0 : D, C = D : D.
/// The trial deviator is S0 + 2 G* D with G* the secant shear modulus (hypoelastic: S0 = s_n,
/// D = de; hyperelastic: S0 = 0, D = dev(eps_e,n) + de), and the returned deviator is
/// s = rho (S0 + 2 G* D), rho = 1 / (1 + 6 G* dgamma) (radial return, Borja & Lee 1990).
struct Frame {
  const MccParameters* par = nullptr;
  bool hyper = false;
  bool log_e = false; ///< Compression::LnELnP: w(t) of secant_log_void_factor in place of v_bar
  bool assoc = true;  ///< M_yield == M: associated flow (MCC)
  double M2y = 0;     ///< M_yield^2: the yield ellipse
  double M2g = 0;     ///< M^2: the plastic potential (critical state)
  double kap = 0, lam = 0; ///< slopes of the chosen compression law (kappa, lambda or _e)
  double v_n = 2, p_n = 1, pc_n = 1;
  double E_v0 = 0; ///< hyperelastic: tr(eps_e,n); hypoelastic 0
  Vec6 S0 = Vec6::Zero();
  Vec6 D = Vec6::Zero();
  Vec6 d_eps = Vec6::Zero();
  double A = 0, t = 0, B = 0, C = 0;
  double E_v = 0; ///< E_v0 + t: the volumetric strain the split u1 + d eps_v^p must add up to
};

Frame make_frame(const MccParameters& par, const MaterialState& start, double p_start,
                 const Vec6& d_eps);

/// Scalars of the return at x, as duals over (u1, dgamma) (N = 2: Newton iterations) or over
/// (u1, dgamma, t, B, C) (N = 5: the consistent tangent, evaluated once per step).
template <int N> struct EvalT {
  Dual<N> p, pc, G, rho, q2;
  Dual<N> r1; ///< E_v - u1 - dgamma g_p: g_p = M^2 (2p - pc) (associated), M^2 p - q^2 / p
              ///< (the potential at M through the stress, non-associated)       [strain]
  Dual<N> f;  ///< q^2 - M_yield^2 p (pc - p)                  [stress^2]
  Dual<N> g;  ///< sqrt((p - pc/2)^2 + q^2/M^2) - pc/2: the same surface as f = 0, homogeneous
              ///< of degree one in stress, so far less curved for Newton     [stress]
  bool finite = true;
  bool pc_floored = false;
};
using Eval = EvalT<5>;
using Eval2 = EvalT<2>;

template <int N> EvalT<N> evaluate_t(const Frame& fr, double u1, double dgamma);
inline Eval evaluate(const Frame& fr, double u1, double dgamma) {
  return evaluate_t<5>(fr, u1, dgamma);
}
inline Eval2 evaluate2(const Frame& fr, double u1, double dgamma) {
  return evaluate_t<2>(fr, u1, dgamma);
}

/// Stress and consistent tangent at a solution; dxdy = d(u1, dgamma) / d(t, B, C).
void assemble(const Frame& fr, const Eval& ev, const Eigen::Matrix<double, 2, 3>& dxdy,
              Vec6& stress, Mat6* tangent);

/// The end state of the increment at a solution (stress, pc, v, elastic and plastic strain).
MaterialState end_state(const Frame& fr, const MaterialState& start, const Eval& ev, double u1,
                        double dgamma, const Vec6& stress);

/// Elastic response to the whole increment (dgamma = 0): stress, state and elastic tangent;
/// trial is evaluate(fr, fr.E_v, 0) when the caller already has it.
void elastic_step(const Frame& fr, const MaterialState& start, MaterialState& out, Mat6* tangent,
                  const Eval* trial = nullptr);

/// The value and (u1, dgamma) partials of a 5-partial evaluation.
inline Eval2 reduce(const Eval& e) {
  Eval2 r;
  const auto cut = [](const Dual<5>& a) {
    Dual<2> b;
    b.v = a.v;
    b.d[0] = a.d[0];
    b.d[1] = a.d[1];
    return b;
  };
  r.p = cut(e.p);
  r.pc = cut(e.pc);
  r.G = cut(e.G);
  r.rho = cut(e.rho);
  r.q2 = cut(e.q2);
  r.r1 = cut(e.r1);
  r.f = cut(e.f);
  r.g = cut(e.g);
  r.finite = e.finite;
  r.pc_floored = e.pc_floored;
  return r;
}

/// The slopes of the chosen compression law.
inline double kappa_of(const MccParameters& p) {
  return p.compression == Compression::VLnP ? p.kappa : p.kappa_e;
}
inline double lambda_of(const MccParameters& p) {
  return p.compression == Compression::VLnP ? p.lambda : p.lambda_e;
}
/// The factor of the volumetric laws at a state: v (v - ln p), v / e (ln e - ln p), so that
/// d ln p = factor d eps_v^e / kappa and d ln pc = factor d eps_v^p / (lambda - kappa).
inline double volume_factor(const MccParameters& p, double v) {
  return p.compression == Compression::VLnP ? v : v / (v - 1.0);
}

/// Stress of a hyperelastic elastic strain (Houlsby 1985), p_bar = p_ref exp(eps_v^e / kappa*).
Vec6 houlsby_stress(const MccParameters& par, const Vec6& eps_e);

/// Integrators behind mcc_step; the start state has passed the policy checks of mcc_step.
StepResult implicit_step(const MccParameters& par, const StepOptions& opt,
                         const MaterialState& start, double p_start, const Vec6& d_eps);
StepResult explicit_step(const MccParameters& par, const StepOptions& opt,
                         const MaterialState& start, double p_start, const Vec6& d_eps);

} // namespace clastic::constitutive::detail
