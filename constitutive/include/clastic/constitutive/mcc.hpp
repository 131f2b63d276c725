// Modified Cam Clay (Roscoe & Burland 1968; Muir Wood 1990 ch. 4):
//   yield       f = q^2 - M^2 p (pc - p)
//   flow        associated
//   hardening   d pc / pc = v d eps_v^p / (lambda - kappa)
//   elasticity  one of three forms (Elasticity below)
// integrated by one of two integrators behind one step function. The same kernel carries the
// two options of breakage Cam Clay (breakage.hpp): a yield ellipse of its own aspect ratio
// M_yield with the plastic potential at M (non-associated), and compression lines straight in
// ln e - ln p; left at their defaults (as `mcc` leaves them) they are MCC exactly.
#pragma once

#include "clastic/constitutive/material.hpp"
#include "clastic/core/params.hpp"

#include <optional>
#include <string>
#include <vector>

namespace clastic::constitutive {

enum class Elasticity {
  ConstantPoisson, ///< hypoelastic K = v p / kappa, G from a constant Poisson ratio nu
  ConstantShear,   ///< hypoelastic K = v p / kappa, constant shear modulus G
  Hyperelastic,    ///< Houlsby (1985): energy-conserving, pressure-dependent K and G
};

enum class Integrator {
  Implicit, ///< closest-point return in invariants (Borja & Lee 1990; Borja 1991)
  Explicit, ///< modified Euler with error control (Sloan, Abbo & Sheng 2001)
};

enum class Compression {
  VLnP,   ///< normal compression and swelling lines straight in v - ln p (lambda, kappa)
  LnELnP, ///< straight in ln e - ln p (lambda_e, kappa_e; McDowell & Bolton 1998)
};

/// The declared defaults of the `material` table (mcc_param_table), the one place they are
/// given: MccParameters{} holds them too.
namespace mcc_default {
inline constexpr double M = 1.25, lambda = 0.2, kappa = 0.02, lambda_e = 0.15, kappa_e = 0.02,
                        nu = 0.25, G = 5e7, g_ratio = 50, kappa_star = 0.01, p_floor = 1.0,
                        pc_floor = 2.0;
} // namespace mcc_default

struct MccParameters {
  double M = mcc_default::M;     ///< critical state stress ratio [-] (the plastic potential's)
  std::optional<double> M_yield; ///< aspect ratio of the yield ellipse; empty: M (associated)
  Compression compression = Compression::VLnP;
  double lambda = mcc_default::lambda;     ///< slope of the NCL in v - ln p [-]
  double kappa = mcc_default::kappa;       ///< slope of unload-reload lines in v - ln p [-]
  double lambda_e = mcc_default::lambda_e; ///< slope of the NCL in ln e - ln p [-] (LnELnP)
  double kappa_e = mcc_default::kappa_e;   ///< slope of unload-reload in ln e - ln p [-] (LnELnP)
  Elasticity elasticity = Elasticity::ConstantPoisson;
  double nu = mcc_default::nu; ///< Poisson ratio (ConstantPoisson) [-]
  double G = mcc_default::G;   ///< shear modulus (ConstantShear) [Pa]
  double g_ratio =
      mcc_default::g_ratio; ///< Houlsby: G = g_ratio p_bar, p_bar = p_ref exp(eps_v^e / kappa*)
  double kappa_star = mcc_default::kappa_star; ///< Houlsby: d eps_v^e / d ln p at q = 0, i.e. the
                                               ///< unload-reload slope in ln v - ln p (Butterfield
                                               ///< 1979), ~ kappa / v
  double p_ref = 1e3; ///< Houlsby: p_bar at zero elastic volumetric strain [Pa]. A gauge
                      ///< only: mcc_isotropic_state / mcc_state_from_stress set eps_e from it,
                      ///< and stresses do not depend on its value
  double p_floor = mcc_default::p_floor; ///< tension/apex policy: smallest mean stress carried [Pa]
  double pc_floor = mcc_default::pc_floor; ///< softening floor on pc [Pa]; must exceed p_floor
};

/// The yield ellipse's aspect ratio: M_yield if given, else M.
inline double yield_ratio(const MccParameters& p) {
  return p.M_yield ? *p.M_yield : p.M;
}

/// Slot of pc in MaterialState::internal (the Cam Clay models' first internal variable).
inline constexpr int kPcSlot = 0;
inline double& pc_of(MaterialState& s) {
  return s.internal[kPcSlot];
}
inline double pc_of(const MaterialState& s) {
  return s.internal[kPcSlot];
}

struct StepOptions {
  Integrator integrator = Integrator::Implicit;
  double tolerance = 1e-8;       ///< explicit: relative local error STOL; implicit: residual tol
  int max_iterations = 25;       ///< implicit: local Newton iterations
  int max_substeps = 100000;     ///< explicit: substeps before giving up
  double drift_tolerance = 1e-9; ///< explicit: |f| / (M^2 pc^2) accepted after correction
};

/// The step function: the pure contract of material.hpp for MCC.
StepResult mcc_step(const MccParameters& par, const StepOptions& opt, const MaterialState& start,
                    const Vec6& d_eps);

/// Yield function value f(p, q, pc) = q^2 - M_yield^2 p (pc - p) (M_yield = M for MCC).
double mcc_yield(const MccParameters& par, double p, double q, double pc);

/// Elastic tangent at a state (for drivers and the FE predictor).
Mat6 mcc_elastic_tangent(const MccParameters& par, const MaterialState& s);

/// An isotropic state on or inside the yield surface: p0 and OCR = pc / p0, void ratio e0.
/// p0 below p_floor (p0 = 0 included) is raised to p_floor (tension/apex policy); pc is
/// max(ocr p0, pc_floor). The elastic strain is consistent with the stress (hyperelastic:
/// eps_v^e = kappa* ln(p0 / p_ref)). Throws clastic::Error for ocr < 1, p0 < 0 or e0 <= 0.
MaterialState mcc_isotropic_state(const MccParameters& par, double p0, double ocr, double e0);

/// A state with a given stress, pc and specific volume, its elastic strain made consistent
/// with the stress (hypoelastic: eps_e = 0 bookkeeping start; hyperelastic: the inverse of the
/// Houlsby law, which exists only for q^2 <= 1.5 g_ratio kappa* p^2). Throws clastic::Error when
/// the stress cannot be represented or the state lies outside the yield surface.
MaterialState mcc_state_from_stress(const MccParameters& par, const Vec6& stress, double pc,
                                    double v);

/// Declared parameters of the `material` section and reading them (with relations checked,
/// e.g. lambda > kappa). mcc_parameters_from also reads the extended keys of breakage Cam Clay
/// (M_yield, compression, lambda_e, kappa_e) where the values have them.
/// The specs of the Cam Clay family, `model` defaulting to `model`; `extended` adds M_yield,
/// compression, lambda_e and kappa_e (breakage_cam_clay).
std::vector<ParamSpec> cam_clay_param_specs(const std::string& model, bool extended);
const ParamTable& mcc_param_table();
MccParameters mcc_parameters_from(const ParamValues& v);
const ParamTable& integrator_param_table();
StepOptions step_options_from(const ParamValues& v);

} // namespace clastic::constitutive
