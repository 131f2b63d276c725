// Modified Cam Clay (Roscoe & Burland 1968; Muir Wood 1990 ch. 4):
//   yield       f = q^2 - M^2 p (pc - p)
//   flow        associated
//   hardening   d pc / pc = v d eps_v^p / (lambda - kappa)
//   elasticity  one of three forms (Elasticity below)
// integrated by one of two integrators behind one step function.
#pragma once

#include "clastic/constitutive/material.hpp"
#include "clastic/core/params.hpp"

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

struct MccParameters {
  double M = 1.25;       ///< critical state stress ratio [-]
  double lambda = 0.2;   ///< slope of the NCL in v - ln p [-]
  double kappa = 0.04;   ///< slope of unload-reload lines in v - ln p [-]
  Elasticity elasticity = Elasticity::ConstantPoisson;
  double nu = 0.25;      ///< Poisson ratio (ConstantPoisson) [-]
  double G = 1e7;        ///< shear modulus (ConstantShear) [Pa]
  double g_ratio = 50;   ///< Houlsby: G = g_ratio * p_bar, p_bar = p_ref exp(eps_v^e / kappa*)
  double p_ref = 1e3;    ///< reference pressure of the hyperelastic potential [Pa] (set from the
                         ///< initial state by mcc_isotropic_state)
  double p_floor = 1.0;  ///< tension/apex policy: smallest mean stress carried [Pa]
  double pc_floor = 1.0; ///< softening floor on pc [Pa]
};

struct StepOptions {
  Integrator integrator = Integrator::Implicit;
  double tolerance = 1e-8;   ///< explicit: relative local error STOL; implicit: residual tol
  int max_iterations = 25;   ///< implicit: local Newton iterations
  int max_substeps = 100000; ///< explicit: substeps before giving up
  double drift_tolerance = 1e-9; ///< explicit: |f| / (M^2 pc^2) accepted after correction
};

/// The step function: the pure contract of material.hpp for MCC.
StepResult mcc_step(const MccParameters& par, const StepOptions& opt, const MaterialState& start,
                    const Vec6& d_eps);

/// Yield function value f(p, q, pc) = q^2 - M^2 p (pc - p).
double mcc_yield(const MccParameters& par, double p, double q, double pc);

/// Elastic tangent at a state (for drivers and the FE predictor).
Mat6 mcc_elastic_tangent(const MccParameters& par, const MaterialState& s);

/// An isotropic state on or inside the yield surface: p0 and OCR = pc / p0, void ratio e0.
MaterialState mcc_isotropic_state(const MccParameters& par, double p0, double ocr, double e0);

/// Declared parameters of the `material` section and reading them (with relations checked,
/// e.g. lambda > kappa).
const ParamTable& mcc_param_table();
MccParameters mcc_parameters_from(const ParamValues& v);
const ParamTable& integrator_param_table();
StepOptions step_options_from(const ParamValues& v);

} // namespace clastic::constitutive
