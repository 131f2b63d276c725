// Breakage Cam Clay (breakage.hpp): its table, its parameters, its step and its registry entry.
#include "clastic/constitutive/breakage.hpp"

#include "clastic/core/error.hpp"
#include "model_cam_clay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clastic::constitutive {

double breakage_at(const BreakageLaw& law, double pc) {
  if (!law.on || !(pc > 0.0)) return law.B0;
  // 1 - exp(-x) as -expm1(-x): exact to round-off for small x (the onset of crushing).
  return law.B0 - (1.0 - law.B0) * std::expm1(-std::pow(pc / law.p_B, law.n_B));
}

StepResult breakage_cam_clay_step(const BreakageCamClayParameters& par, const StepOptions& opt,
                                  const MaterialState& start, const Vec6& d_eps) {
  StepResult r = mcc_step(par.cam_clay, opt, start, d_eps);
  if (r.status != StepStatus::Ok) return r;
  if (!std::isfinite(breakage_of(start)) || breakage_of(start) < 0.0 || breakage_of(start) > 1.0) {
    r.status = StepStatus::Failed;
    r.reason = "breakage B of the start state outside [0, 1]";
    r.state = start;
    return r;
  }
  // B never decreases: elastic steps, unloading and softening (pc falling) keep it.
  breakage_of(r.state) = std::max(breakage_of(start), breakage_at(par.breakage, pc_of(r.state)));
  return r;
}

MaterialState breakage_cam_clay_isotropic_state(const BreakageCamClayParameters& par, double p0,
                                                double pc0, double e0) {
  MaterialState s = mcc_isotropic_state(par.cam_clay, p0, pc0 / p0, e0);
  breakage_of(s) = breakage_at(par.breakage, pc_of(s));
  return s;
}

const ParamTable& breakage_cam_clay_param_table() {
  static const ParamTable t = [] {
    std::vector<ParamSpec> specs = cam_clay_param_specs("breakage_cam_clay", true);
    specs.push_back(choice("breakage_law", {"weibull", "none"}, "weibull",
                           "B on the normal compression line as a Weibull law of pc, B = B0 + "
                           "(1 - B0)(1 - exp(-(pc / p_B)^n_B)), or none (B stays B0)"));
    specs.push_back(real("B0", "-", 0.0, 0.0, 1.0,
                         "breakage at pc -> 0 (bonds broken before loading)", false, true));
    specs.push_back(positive("p_B", "Pa", 1.8e8,
                             "Weibull scale pressure of breakage: B_ncl = B0 + (1 - B0)(1 - 1/e) "
                             "at pc = p_B"));
    specs.push_back(positive("n_B", "-", 0.7, "Weibull modulus of breakage against pc"));
    return ParamTable(
        "material (breakage_cam_clay)",
        "Breakage Cam Clay: MCC whose hardening carries grain crushing, the fraction of bonds "
        "broken B a Weibull law of pc on the normal compression line (loci of equal B are yield "
        "surfaces), optionally a yield ellipse of its own aspect ratio M_yield with the plastic "
        "potential at the critical state M, and normal compression straight in ln e - ln p "
        "(docs/constitutive.md). Defaults of the breakage law: the 389-grain Test 3 of "
        "docs/soil-paper.md (13, 21, 30 % of bonds broken at 10, 20, 40 MPa).",
        std::move(specs));
  }();
  return t;
}

BreakageCamClayParameters breakage_cam_clay_parameters_from(const ParamValues& v) {
  BreakageCamClayParameters p;
  p.cam_clay = mcc_parameters_from(v);
  p.breakage.on = v.text("breakage_law") == "weibull";
  p.breakage.B0 = v.real("B0");
  p.breakage.p_B = v.real("p_B");
  p.breakage.n_B = v.real("n_B");
  const auto only_weibull = [&](const char* name) {
    v.require(!v.given(name) || p.breakage.on, name, "not used by breakage_law: none",
              "remove it, or set breakage_law: weibull");
  };
  only_weibull("p_B");
  only_weibull("n_B");
  return p;
}

MaterialModel breakage_cam_clay_model() {
  MaterialModel m;
  m.name = "breakage_cam_clay";
  m.doc = "MCC with grain crushing: B(pc) Weibull, optional yield-surface shape and ln e - ln p";
  m.table = &breakage_cam_clay_param_table;
  m.build = [](const ParamValues& v, const StepOptions& opt) -> MaterialPtr {
    const BreakageCamClayParameters p = breakage_cam_clay_parameters_from(v);
    return std::make_shared<detail::CamClayMaterial>("breakage_cam_clay", p.cam_clay, opt,
                                                     p.breakage);
  };
  return m;
}

} // namespace clastic::constitutive
