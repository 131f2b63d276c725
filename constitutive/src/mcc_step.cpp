// mcc_step: the admissibility checks and the tension/apex policy around both integrators
// (docs/constitutive.md, "Tension and the apex"), and the small public helpers of mcc.hpp.
#include "clastic/core/error.hpp"
#include "mcc_detail.hpp"

#include <algorithm>
#include <string>

namespace clastic::constitutive {

using detail::unit_m;

double mcc_yield(const MccParameters& par, double p, double q, double pc) {
  const double M = yield_ratio(par);
  return q * q - M * M * p * (pc - p);
}

namespace {

StepResult failed(const MaterialState& start, const char* why) {
  StepResult r;
  r.status = StepStatus::Failed;
  r.reason = why;
  r.state = start;
  return r;
}

/// The mean stress the elastic law starts from: the stress itself (hypoelastic, raised to
/// p_floor) or the stress of the elastic strain (hyperelastic).
double start_pressure(const MccParameters& par, const MaterialState& s) {
  if (par.elasticity == Elasticity::Hyperelastic) return mean_stress(s.stress);
  return std::max(mean_stress(s.stress), par.p_floor);
}

/// The point has been pulled apart (p would fall below p_floor): it carries the apex stress
/// p_floor I with no deviator; the rest of the increment is plastic (separation) strain.
void apply_apex(const MccParameters& par, const MaterialState& start, const Vec6& d_eps,
                StepResult& r) {
  MaterialState s = r.state;
  s.stress = par.p_floor * unit_m();
  pc_of(s) = std::max(pc_of(s), par.pc_floor);
  if (par.elasticity == Elasticity::Hyperelastic) {
    s.eps_e = (par.kappa_star * std::log(par.p_floor / par.p_ref) / 3.0) * unit_m();
  } else {
    // Elastic volumetric strain that takes p_n to p_floor along the swelling line.
    const double p_n = start_pressure(par, start);
    const double ev_e =
        detail::kappa_of(par) / detail::volume_factor(par, start.v) * std::log(par.p_floor / p_n);
    s.eps_e = start.eps_e + (ev_e / 3.0) * unit_m();
  }
  s.eps_p = start.eps_p + d_eps - (s.eps_e - start.eps_e);
  r.state = s;
  r.tangent = mcc_elastic_tangent(par, s);
  r.plastic = true;
  r.reason = "apex: mean stress held at p_floor, deviator zero (tangent is the elastic one)";
}

} // namespace

StepResult mcc_step(const MccParameters& par, const StepOptions& opt, const MaterialState& start,
                    const Vec6& d_eps) {
  if (!d_eps.allFinite() || !start.stress.allFinite() || !start.eps_e.allFinite() ||
      !start.eps_p.allFinite() || !std::isfinite(pc_of(start)) || !std::isfinite(start.v))
    return failed(start, "non-finite strain increment or start state");
  if (!(start.v > 0.0)) return failed(start, "specific volume v <= 0");
  if (pc_of(start) < 0.0) return failed(start, "preconsolidation pressure pc < 0");
  const double p_n = mean_stress(start.stress);
  if (p_n < -par.p_floor)
    return failed(start, "start state in tension (p < -p_floor): MCC carries no tension");
  if (par.elasticity == Elasticity::Hyperelastic) {
    // The Houlsby stress is a function of the elastic strain; a state whose stress does not
    // match it (e.g. built without mcc_isotropic_state) would silently jump.
    const Vec6 s_e = detail::houlsby_stress(par, start.eps_e);
    if ((s_e - start.stress).norm() > 1e-6 * (start.stress.norm() + par.p_floor))
      return failed(start, "hyperelastic: stress does not match the elastic strain (build the "
                           "state with mcc_isotropic_state or mcc_state_from_stress)");
  }
  const double p0 = start_pressure(par, start);
  const double pc0 = std::max(pc_of(start), par.pc_floor);
  // Admissible start: on or inside the yield surface (to a relative 1e-6, well above the
  // integrators' own end-of-step tolerances).
  const double q0 = deviator_q(start.stress);
  const double My = yield_ratio(par);
  if (mcc_yield(par, p0, q0, pc0) > 1e-6 * My * My * pc0 * pc0)
    return failed(start, "start state outside the yield surface");

  StepResult r = opt.integrator == Integrator::Implicit
                     ? detail::implicit_step(par, opt, start, p0, d_eps)
                     : detail::explicit_step(par, opt, start, p0, d_eps);
  if (r.status == StepStatus::Ok && mean_stress(r.state.stress) < par.p_floor)
    apply_apex(par, start, d_eps, r);
  else if (r.status == StepStatus::Ok && p_n < par.p_floor &&
           par.elasticity != Elasticity::Hyperelastic)
    r.reason = "start mean stress raised to p_floor";
  return r;
}

Mat6 mcc_elastic_tangent(const MccParameters& par, const MaterialState& s) {
  const detail::Frame fr = detail::make_frame(par, s, start_pressure(par, s), Vec6::Zero());
  MaterialState out;
  Mat6 D;
  detail::elastic_step(fr, s, out, &D);
  return D;
}

MaterialState mcc_isotropic_state(const MccParameters& par, double p0, double ocr, double e0) {
  if (!(p0 >= 0.0) || !(ocr >= 1.0) || !(e0 > 0.0))
    throw Error(
        "mcc_isotropic_state: need p0 >= 0, ocr >= 1 and e0 > 0 (got p0 = " + std::to_string(p0) +
        ", ocr = " + std::to_string(ocr) + ", e0 = " + std::to_string(e0) + ")");
  const double p = std::max(p0, par.p_floor);
  return mcc_state_from_stress(par, p * unit_m(), std::max(ocr * p, par.pc_floor), 1.0 + e0);
}

MaterialState mcc_state_from_stress(const MccParameters& par, const Vec6& stress, double pc,
                                    double v) {
  MaterialState s;
  s.stress = stress;
  pc_of(s) = pc;
  s.v = v;
  const double p = mean_stress(stress), q = deviator_q(stress);
  if (!(p > 0.0) || !(pc > 0.0) || !(v > 0.0))
    throw Error("mcc_state_from_stress: need p > 0, pc > 0 and v > 0");
  if (mcc_yield(par, p, q, pc) > 1e-12 * yield_ratio(par) * yield_ratio(par) * pc * pc)
    throw Error("mcc_state_from_stress: the stress lies outside the yield surface");
  if (par.elasticity == Elasticity::Hyperelastic) {
    // Invert p = p_bar + q^2 / (6 g kappa* p_bar), q = 3 g p_bar eps_q^e (Houlsby 1985): the
    // larger root of p_bar^2 - p p_bar + q^2 / (6 g kappa*) = 0, the one with p_bar = p at q = 0.
    const double g = par.g_ratio, ks = par.kappa_star;
    const double disc = p * p - 2.0 * q * q / (3.0 * g * ks);
    if (disc < 0.0)
      throw Error("mcc_state_from_stress: q^2 > 1.5 g_ratio kappa* p^2 cannot be represented by "
                  "the Houlsby potential");
    const double pbar = 0.5 * (p + std::sqrt(disc));
    const Vec6 e = detail::stress_deviator(stress) / (2.0 * g * pbar);
    s.eps_e = (ks * std::log(pbar / par.p_ref) / 3.0) * unit_m() + detail::to_engineering(e);
    s.stress = detail::houlsby_stress(par, s.eps_e); // identical to round-off
  }
  return s;
}

} // namespace clastic::constitutive
