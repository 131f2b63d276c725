// Explicit modified-Euler integration of MCC with automatic error control, yield-surface
// intersection and consistent drift correction (Sloan, Abbo & Sheng 2001, "Refined explicit
// integration of elastoplastic models with automatic error control", Eng. Comput. 18).
//
//  1. Elastic part. From a start inside the surface, the exact elastic response (the closed
//     form of mcc_kernel.cpp) to a fraction alpha of the increment is followed to the surface:
//     f(alpha) = 0 by the Pegasus method. From a start on the surface with an elastic trial
//     increment pointing inwards (cos theta = b . dsigma_e / |b| |dsigma_e| < -LTOL), the path
//     may leave the elastic region and re-enter it (elastoplastic unloading): [0, 1] is
//     sampled in NSUB parts for a point inside, and Pegasus runs between it and alpha = 1.
//  2. Plastic part (1 - alpha) d eps in substeps dT: two Euler estimates (at the substep
//     start and at the first estimate), their mean as the update, and the local error
//     R = |dsigma_2 - dsigma_1| / (2 |sigma|) (and the same for pc). Accept if R <= STOL and
//     grow dT by q = min(0.9 sqrt(STOL / R), 1.1); otherwise shrink by max(q, 0.1).
//  3. Drift. After each accepted substep with |f| > FTOL (M pc)^2, the consistent correction
//     dl = f / (b . De b + H), sigma -= dl De b, pc += dl (pc v / (lambda - kappa)) f_p, from
//     the uncorrected state; if it fails to reduce |f|, the normal correction along b.
//
// Hyperelastic states are integrated in elastic strain (eps_e -= d eps^p) with the stress
// evaluated from the potential, so the elastic part stays exactly conservative.
//
// Non-associated flow (breakage Cam Clay with M_yield != M): the plastic strain follows
// a = dg/dsigma of the potential at M through the stress, dlambda = b . De d / (b . De a + H),
// and the drift correction moves along De a; with M_yield == M, a is b and all is MCC.
//
// Tangent: the continuum elastoplastic tangent De - De a b^T De / (b . De a + H) at the end
// state (elastic tangent of the closed form after a fully elastic step). It is not consistent
// with the algorithm; a global Newton using it converges linearly (docs/constitutive.md).
#include "mcc_detail.hpp"

#include <algorithm>

namespace clastic::constitutive::detail {

namespace {

constexpr double kLtol = 1e-6;  // unloading test on cos theta (Sloan et al. 2001)
constexpr int kNsub = 10;       // samples in the elastoplastic unloading search
constexpr double kDtMin = 1e-9; // smallest substep (fraction of the plastic part)
constexpr int kMaxDrift = 10;   // drift-correction iterations
constexpr int kMaxPegasus = 60;

struct Ctx {
  const MccParameters& par;
  double M2;              ///< M_yield^2: the yield ellipse
  double lam_minus_kappa; ///< of the chosen compression law
  double M2g;             ///< M^2: the plastic potential (critical state)
  bool assoc;             ///< M_yield == M: the flow direction is the yield normal
};

double p_of(const MaterialState& s) {
  return mean_stress(s.stress);
}

/// Relative yield value f / (M pc)^2.
double f_rel(const Ctx& c, const MaterialState& s) {
  const double p = p_of(s);
  return mcc_yield(c.par, p, deviator_q(s.stress), pc_of(s)) / (c.M2 * pc_of(s) * pc_of(s));
}

/// b = df/dsigma as an engineering-strain-like vector: (f_p / 3) m + 3 W s. It is also the
/// plastic strain direction when the flow is associated.
Vec6 gradient(const Ctx& c, const MaterialState& s) {
  const double p = p_of(s);
  const double fp = c.M2 * (2.0 * p - pc_of(s));
  return (fp / 3.0) * unit_m() + 3.0 * to_engineering(stress_deviator(s.stress));
}

/// g_p, the volumetric part of the flow direction: f_p (associated) or, for the potential
/// g = q^2 - M^2 p (p_g - p) through the stress, M^2 p - q^2 / p.
double flow_p(const Ctx& c, const MaterialState& s) {
  const double p = p_of(s);
  if (c.assoc) return c.M2 * (2.0 * p - pc_of(s));
  const double q = deviator_q(s.stress);
  return c.M2g * p - q * q / p;
}

/// a = dg/dsigma, the plastic strain direction: b when associated.
Vec6 flow_direction(const Ctx& c, const MaterialState& s) {
  if (c.assoc) return gradient(c, s);
  return (flow_p(c, s) / 3.0) * unit_m() + 3.0 * to_engineering(stress_deviator(s.stress));
}

/// d pc / d lambda = pc v g_p / (lambda - kappa) (v / e for ln e - ln p); zero once pc sits on
/// its floor and softens.
double pc_rate(const Ctx& c, const MaterialState& s) {
  const double fp = flow_p(c, s);
  const double r = pc_of(s) * volume_factor(c.par, s.v) * fp / c.lam_minus_kappa;
  return (pc_of(s) <= c.par.pc_floor && r < 0.0) ? 0.0 : r;
}

/// Exact elastic response from s0 to the strain d.
MaterialState elastic_to(const Ctx& c, const MaterialState& s0, const Vec6& d, Mat6* tangent) {
  const Frame fr = make_frame(c.par, s0, p_of(s0), d);
  MaterialState out;
  elastic_step(fr, s0, out, tangent);
  return out;
}

/// One forward-Euler plastic estimate from s for strain d.
struct Euler {
  Vec6 dsig, deps_p;
  double dpc = 0;
  bool ok = true;
};

Euler euler(const Ctx& c, const MaterialState& s, const Vec6& d) {
  Euler e;
  const Mat6 De = mcc_elastic_tangent(c.par, s);
  const Vec6 b = gradient(c, s);
  const Vec6 a = flow_direction(c, s);
  const Vec6 Deb = De * b;
  const Vec6 Dea = De * a;
  const double hp = pc_rate(c, s);
  // H = -df/dpc * dpc/dlambda, df/dpc = -M_yield^2 p; dlambda = b De d / (b De a + H).
  const double denom = b.dot(Dea) + c.M2 * p_of(s) * hp;
  if (!(denom > 0.0)) {
    e.ok = false;
    return e;
  }
  const double dl = std::max(Deb.dot(d) / denom, 0.0); // unloading within a substep: elastic
  e.deps_p = dl * a;
  e.dpc = dl * hp;
  if (c.par.elasticity == Elasticity::Hyperelastic)
    e.dsig = houlsby_stress(c.par, s.eps_e + d - e.deps_p) - s.stress;
  else
    e.dsig = De * (d - e.deps_p);
  return e;
}

/// s advanced by strain d with plastic strain dep, stress change dsig and pc change dpc.
MaterialState advance(const Ctx& c, const MaterialState& s, const Vec6& d, const Vec6& dep,
                      const Vec6& dsig, double dpc) {
  MaterialState n = s;
  n.eps_p += dep;
  n.eps_e += d - dep;
  n.stress = c.par.elasticity == Elasticity::Hyperelastic ? houlsby_stress(c.par, n.eps_e)
                                                          : Vec6(s.stress + dsig);
  pc_of(n) = std::max(pc_of(s) + dpc, c.par.pc_floor);
  n.v = s.v * std::exp(-(d[0] + d[1] + d[2]));
  return n;
}

/// Drift correction back to |f| <= FTOL (M pc)^2; false if it does not get there.
bool correct_drift(const Ctx& c, double ftol, MaterialState& s) {
  const bool hyper = c.par.elasticity == Elasticity::Hyperelastic;
  for (int k = 0; k < kMaxDrift; ++k) {
    const double f0 = f_rel(c, s);
    if (std::abs(f0) <= ftol) return true;
    const double f = f0 * c.M2 * pc_of(s) * pc_of(s);
    const Mat6 De = mcc_elastic_tangent(c.par, s);
    const Vec6 b = gradient(c, s);
    const Vec6 a = flow_direction(c, s);
    const Vec6 Deb = De * b;
    const Vec6 Dea = De * a;
    const double hp = pc_rate(c, s);
    const double denom = b.dot(Dea) + c.M2 * p_of(s) * hp;
    MaterialState t = s;
    if (denom > 0.0) { // consistent correction (Sloan et al. 2001, eq. 43-45)
      const double dl = f / denom;
      t = advance(c, s, Vec6::Zero(), dl * a, -dl * Dea, dl * hp);
    }
    if (!(denom > 0.0) || !(std::abs(f_rel(c, t)) < std::abs(f0)) || !t.stress.allFinite()) {
      // Normal correction: along b in stress (hypoelastic) or in elastic strain (hyperelastic).
      t = s;
      if (hyper) {
        const double dl = f / b.dot(Deb);
        t = advance(c, s, Vec6::Zero(), dl * b, Vec6::Zero(), 0.0);
      } else {
        const double dl = f / b.squaredNorm();
        t.stress = s.stress - dl * b;
      }
    }
    if (!t.stress.allFinite()) return false;
    s = t;
  }
  return std::abs(f_rel(c, s)) <= ftol;
}

/// Pegasus on alpha in [a0, a1] with f(a0) < 0 < f(a1) along the elastic path from s0.
double pegasus(const Ctx& c, const MaterialState& s0, const Vec6& d, double a0, double f0,
               double a1, double f1, double ftol) {
  double a = a1;
  for (int k = 0; k < kMaxPegasus; ++k) {
    a = a1 - f1 * (a1 - a0) / (f1 - f0);
    const double fa = f_rel(c, elastic_to(c, s0, a * d, nullptr));
    if (std::abs(fa) <= ftol) break;
    if (fa * f1 < 0.0) {
      a0 = a1;
      f0 = f1;
    } else {
      f0 = f0 * f1 / (f1 + fa);
    }
    a1 = a;
    f1 = fa;
  }
  return a;
}

StepResult cut(const MaterialState& start, const char* why, int substeps) {
  StepResult r;
  r.status = StepStatus::Cut;
  r.cut_factor = 0.5;
  r.reason = why;
  r.state = start;
  r.substeps = substeps;
  return r;
}

} // namespace

StepResult explicit_step(const MccParameters& par, const StepOptions& opt,
                         const MaterialState& start, double p_start, const Vec6& d_eps) {
  const double My = yield_ratio(par);
  const Ctx c{par, My * My, lambda_of(par) - kappa_of(par), par.M * par.M, My == par.M};
  const double ftol = opt.drift_tolerance;
  // The start as the elastic law sees it (p raised to p_floor, pc to pc_floor).
  MaterialState s0 = start;
  if (par.elasticity != Elasticity::Hyperelastic)
    s0.stress = p_start * unit_m() + stress_deviator(start.stress);
  pc_of(s0) = std::max(pc_of(start), par.pc_floor);

  StepResult res;
  // 1. Elastic part.
  Mat6 De_end;
  const MaterialState trial = elastic_to(c, s0, d_eps, &De_end);
  const double f_start = f_rel(c, s0), f_trial = f_rel(c, trial);
  if (!std::isfinite(f_trial)) return cut(start, "explicit: elastic predictor overflows", 0);
  double alpha = 0.0;
  if (f_trial <= ftol) { // the whole increment is elastic (the surface is convex)
    res.state = trial;
    res.tangent = De_end;
    return res;
  }
  if (f_start < -ftol) {
    alpha = pegasus(c, s0, d_eps, 0.0, f_start, 1.0, f_trial, ftol);
  } else {
    const Vec6 b = gradient(c, s0);
    const Vec6 dse = mcc_elastic_tangent(par, s0) * d_eps;
    const double cos_theta = b.dot(dse) / (b.norm() * dse.norm());
    if (cos_theta < -kLtol) { // elastoplastic unloading: find a point inside, then re-entry
      for (int j = 1; j < kNsub; ++j) {
        const double aj = static_cast<double>(j) / kNsub;
        const double fj = f_rel(c, elastic_to(c, s0, aj * d_eps, nullptr));
        if (fj < -ftol) {
          alpha = pegasus(c, s0, d_eps, aj, fj, 1.0, f_trial, ftol);
          break;
        }
      }
    }
  }
  MaterialState s = alpha > 0.0 ? elastic_to(c, s0, alpha * d_eps, nullptr) : s0;

  // 2. Plastic part in substeps with error control.
  const Vec6 d_pl = (1.0 - alpha) * d_eps;
  double T = 0.0, dT = 1.0;
  bool last_failed = false;
  int n_sub = 0;
  while (T < 1.0) {
    if (++n_sub > opt.max_substeps) return cut(start, "explicit: too many substeps", n_sub);
    const Vec6 d = dT * d_pl;
    const Euler e1 = euler(c, s, d);
    if (!e1.ok) return cut(start, "explicit: no plastic modulus (b De b + H <= 0)", n_sub);
    const MaterialState s1 = advance(c, s, d, e1.deps_p, e1.dsig, e1.dpc);
    const Euler e2 = euler(c, s1, d);
    double R = 1e300;
    MaterialState sn;
    if (e2.ok) {
      const Vec6 dep = 0.5 * (e1.deps_p + e2.deps_p);
      sn = advance(c, s, d, dep, 0.5 * (e1.dsig + e2.dsig), 0.5 * (e1.dpc + e2.dpc));
      const double rs = 0.5 * (e2.dsig - e1.dsig).norm() / sn.stress.norm();
      const double rp = 0.5 * std::abs(e2.dpc - e1.dpc) / pc_of(sn);
      R = std::max({rs, rp, 1e-16});
      if (!std::isfinite(R) || !(p_of(sn) > 0.0)) R = 1e300;
    }
    if (R > opt.tolerance) { // reject and shrink
      const double q = std::max(0.9 * std::sqrt(opt.tolerance / R), 0.1);
      if (dT <= kDtMin) return cut(start, "explicit: substep below the minimum", n_sub);
      dT = std::max(q * dT, kDtMin);
      last_failed = true;
      continue;
    }
    if (!correct_drift(c, ftol, sn)) return cut(start, "explicit: drift correction failed", n_sub);
    s = sn;
    T += dT;
    double q = std::min(0.9 * std::sqrt(opt.tolerance / R), 1.1);
    if (last_failed) q = std::min(q, 1.0);
    last_failed = false;
    dT = std::max(q * dT, kDtMin);
    dT = std::min(dT, 1.0 - T);
  }
  res.substeps = n_sub;
  res.state = s;
  res.plastic = true;
  // Continuum elastoplastic tangent at the end state.
  const Mat6 De = mcc_elastic_tangent(par, s);
  const Vec6 b = gradient(c, s);
  const Vec6 Deb = De * b;
  const Vec6 Dea = De * flow_direction(c, s);
  const double denom = b.dot(Dea) + c.M2 * p_of(s) * pc_rate(c, s);
  res.tangent = denom > 0.0 ? Mat6(De - Dea * Deb.transpose() / denom) : De;
  return res;
}

} // namespace clastic::constitutive::detail
