// Breakage Cam Clay (`model: breakage_cam_clay`; docs/constitutive.md, "Breakage Cam Clay"):
// Modified Cam Clay whose hardening carries the grains' crushing.
//
//   breakage    B = max(B_n, B_ncl(pc)),  B_ncl(pc) = B0 + (1 - B0) (1 - exp(-(pc / p_B)^n_B))
//               (Weibull in pc: the bonds' strengths are Weibull-distributed; on the isotropic
//               normal compression line pc = p, so B(p) is the declared law there, and a locus
//               of equal B is a yield surface, the seed paper's claim). B never decreases.
//   yield       f = q^2 - M_yield^2 p (pc - p)   (aspect ratio M_yield, default M)
//   potential   g = q^2 - M^2 p (p_g - p) through the current stress (critical state at q/p = M;
//               non-associated flow when M_yield != M, MCC exactly when they are equal)
//   hardening   d ln pc = v d eps_v^p / (lambda - kappa)           (compression: v_ln_p)
//               d ln pc = (v / e) d eps_v^p / (lambda_e - kappa_e) (compression: ln_e_ln_p,
//               normal compression and swelling lines straight in ln e - ln p, McDowell &
//               Bolton 1998; Butterfield 1979 for the ln v form)
// The stress integration is the MCC kernel (implicit with the consistent tangent, or explicit
// with error control); B is an output of pc, with no effect on the stresses.
#pragma once

#include "clastic/constitutive/mcc.hpp"

namespace clastic::constitutive {

/// Slot of B in MaterialState::internal (pc is slot kPcSlot).
inline constexpr int kBreakageSlot = 1;
inline double& breakage_of(MaterialState& s) {
  return s.internal[kBreakageSlot];
}
inline double breakage_of(const MaterialState& s) {
  return s.internal[kBreakageSlot];
}

struct BreakageLaw {
  bool on = true;     ///< false: B keeps its initial value B0
  double B0 = 0.0;    ///< breakage at pc -> 0 (e.g. bonds broken by the preparation) [-]
  double p_B = 1.8e8; ///< Weibull scale pressure [Pa]
  double n_B = 0.7;   ///< Weibull modulus of breakage against pc [-]
};

/// B_ncl(pc): the breakage on the normal compression line at preconsolidation pressure pc
/// (B0 when the law is off).
double breakage_at(const BreakageLaw& law, double pc);

struct BreakageCamClayParameters {
  MccParameters cam_clay;
  BreakageLaw breakage;
};

/// One step: mcc_step on the Cam Clay parameters, then B = max(B_start, B_ncl(pc_end)).
StepResult breakage_cam_clay_step(const BreakageCamClayParameters& par, const StepOptions& opt,
                                  const MaterialState& start, const Vec6& d_eps);

/// An isotropic state at p0 with pc0 and e0, and B = B_ncl(pc0).
MaterialState breakage_cam_clay_isotropic_state(const BreakageCamClayParameters& par, double p0,
                                                double pc0, double e0);

const ParamTable& breakage_cam_clay_param_table();
BreakageCamClayParameters breakage_cam_clay_parameters_from(const ParamValues& v);

} // namespace clastic::constitutive
