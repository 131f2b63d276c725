// Closed-form solutions of Modified Cam Clay along element-test paths: the independent
// references that the integrators and the element-test driver are checked against
// (docs/element-test.md). They use nothing of the integrators: analytic formulas where the rate
// equations integrate in closed form, an adaptive Gauss-Kronrod quadrature of the same rate
// equations where they do not (shear strains along drained paths, whose specific volume varies).
//
// Rate equations (Muir Wood 1990 ch. 4 and 6; Roscoe & Burland 1968), compression positive,
// triaxial invariants p = (s_a + 2 s_r)/3, q = s_a - s_r (signed: negative in extension),
// eps_v = e_a + 2 e_r, eps_q = 2/3 (e_a - e_r), eta = q / p:
//   volume          dv = -v d eps_v                  (v = v0 exp(-eps_v), as material.hpp)
//   elastic         v d eps_v^e = kappa dp / p,      d eps_q^e = dq / (3 G)
//                   G constant, or G = 3 K (1 - 2 nu) / (2 (1 + nu)) with K = v p / kappa
//   yield           f = q^2 - M^2 p (pc - p) = 0     <=>  pc = p (1 + eta^2 / M^2)
//   flow            d eps_q^p / d eps_v^p = 2 eta / (M^2 - eta^2)   (associated)
//   hardening       v d eps_v^p = (lambda - kappa) d pc / pc
// Only the two hypoelastic forms have closed forms here; the Houlsby form is rejected.
#pragma once

#include "clastic/constitutive/mcc.hpp"

#include <functional>

namespace clastic::constitutive::closed_form {

/// A point of a triaxial closed-form solution; strains count from the start of the path.
struct PathPoint {
  double p = 0, q = 0;         ///< effective mean and deviator stress [Pa]
  double eps_v = 0, eps_q = 0; ///< volumetric and (signed) shear strain since the start
  double eps_a = 0;            ///< axial strain since the start: eps_v / 3 + eps_q
  double v = 0, pc = 0;        ///< specific volume, preconsolidation pressure
  double u = 0;                ///< excess pore pressure (undrained, constant cell pressure)
};

/// Undrained triaxial compression at constant cell pressure from an isotropic state
/// (p0, pc0 = OCR p0, v0), for OCR != 2 (OCR = 2 yields on the critical state line).
/// eps_v = 0 makes v constant and the elastic volumetric strain cancel the plastic one:
/// kappa ln p + (lambda - kappa) ln pc = const (Muir Wood 1990 sec. 6.3), so on the yield surface
///   p(eta) = p0 [OCR / (1 + eta^2 / M^2)]^L,   L = (lambda - kappa) / lambda,
/// failure p'_f = p0 (OCR / 2)^L, q_f = M p'_f, s_u = q_f / 2, u = p0 + q / 3 - p. The shear
/// strain integrates in closed form in eta (partial fractions):
///   eps_q^p = kappa L / (v0 M) [ln|(M + eta)/(M - eta)| - 2 atan(eta / M)]_{eta_y}^{eta}
///   eps_q^e = q / (3 G)                                         (constant G)
///   eps_q^e = kappa / (c v0) [eta_y + E(eta) - E(eta_y)],  c = 9 (1 - 2 nu) / (2 (1 + nu)),
///             E(eta) = eta - 2 L (eta - M atan(eta / M))        (constant nu)
/// with eta_y = M sqrt(OCR - 1) the stress ratio at first yield (p = p0 before it).
class UndrainedTriaxial {
public:
  UndrainedTriaxial(const MccParameters& par, double p0, double pc0, double v0);

  [[nodiscard]] double p_failure() const { return p_f_; } ///< p'_f on the critical state line
  [[nodiscard]] double q_failure() const { return par_.M * p_f_; }
  [[nodiscard]] double su() const { return 0.5 * q_failure(); } ///< undrained strength
  [[nodiscard]] double eta_yield() const { return eta_y_; }
  [[nodiscard]] double q_yield() const { return eta_y_ * p0_; }
  [[nodiscard]] double eps_q_yield() const;                       ///< shear strain at first yield
  [[nodiscard]] bool dry_side() const { return eta_y_ > par_.M; } ///< OCR > 2

  /// The state where the stress ratio is eta, eta between eta_yield and M (M excluded).
  [[nodiscard]] PathPoint at_eta(double eta) const;
  /// The state at shear strain eps_q >= 0 (elastic, or by bisection on the plastic branch).
  [[nodiscard]] PathPoint at_eps_q(double eps_q) const;
  /// Deviator stress on the undrained path at mean stress p (plastic branch).
  [[nodiscard]] double q_at_p(double p) const;

private:
  MccParameters par_;
  double p0_, pc0_, v0_, L_, eta_y_, p_f_;
  [[nodiscard]] double shear_modulus(double p) const;
  [[nodiscard]] double eps_q_plastic(double eta) const;
  [[nodiscard]] double eps_q_elastic(double eta) const;
};

/// A straight drained stress path p = p0 + a t, q = q0 + b t (t >= 0) from a state inside or on
/// the yield surface: (a, b) = (1, 3) is triaxial compression at constant cell pressure,
/// (-1, -3) extension by axial unloading, (0, 1) constant p, (1, k) dq/dp = k, (1, 0) isotropic
/// loading. Elastic until f = 0 (a quadratic in t), then hardening on the surface with
/// pc = p + q^2 / (M^2 p). The volume integrates exactly:
///   v = v0 - kappa ln(p / p0) - (lambda - kappa) ln(pc / pc0),   eps_v = ln(v0 / v),
/// which contains the normal compression line (slope lambda) and the swelling lines (kappa);
/// the shear strain needs v along the path and is integrated by adaptive quadrature:
///   eps_q^p = int (lambda - kappa) / v  2 eta / (M^2 - eta^2)  d ln pc,
///   eps_q^e = int dq / (3 G(p, v)).
/// Valid until |eta| reaches M (t_critical): a stress-controlled path cannot pass it.
class DrainedStressPath {
public:
  DrainedStressPath(const MccParameters& par, double p0, double q0, double pc0, double v0, double a,
                    double b);

  [[nodiscard]] double t_yield() const { return t_y_; }
  /// Path parameter where |eta| = M (infinity if the path never reaches it).
  [[nodiscard]] double t_critical() const { return t_cs_; }
  [[nodiscard]] double t_at_p(double p) const;
  [[nodiscard]] double t_at_q(double q) const;
  [[nodiscard]] double t_at_eta(double eta) const;

  [[nodiscard]] PathPoint at(double t) const;

private:
  MccParameters par_;
  double p0_, q0_, pc0_, v0_, a_, b_, t_y_, t_cs_;
  double cs_sign_ = 0; ///< +1 / -1: t_cs_ is where eta = +M / -M; 0: no crossing (p -> 0)
  [[nodiscard]] double pc_at(double t) const;
  [[nodiscard]] double v_at(double t) const;
};

/// MCC's own coefficient of earth pressure at rest for normal compression (constant nu):
/// under oedometric strain (d eps_q / d eps_v = 2/3) the stress ratio is constant, eta_K0, root
/// in (0, M) of  eta [2 kappa (1 + nu) / (9 (1 - 2 nu)) + 2 (lambda - kappa) / (M^2 - eta^2)]
/// = 2 lambda / 3  (elastic plus plastic strain rates, each proportional to dp / (v p));
/// K0 = s_h / s_v = (3 - eta_K0) / (3 + 2 eta_K0).
struct K0Solution {
  double eta = 0;
  double k0 = 0;
};
K0Solution k0_normal_compression(const MccParameters& par);

/// Adaptive Gauss-Kronrod (7-15) quadrature of f on [a, b] to relative tolerance rel_tol
/// (absolute floor abs_tol); throws NumericalError if it cannot reach it.
double integrate(const std::function<double(double)>& f, double a, double b, double rel_tol = 1e-13,
                 double abs_tol = 0.0);

} // namespace clastic::constitutive::closed_form
