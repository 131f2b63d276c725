// Undrained triaxial compression of Modified Cam Clay in closed form (closed_form.hpp;
// Muir Wood 1990 sec. 6.3 for the stress path, the shear strain by partial fractions in eta).
#include "clastic/constitutive/closed_form.hpp"

#include "clastic/core/error.hpp"

#include <cmath>
#include <stdexcept>

namespace clastic::constitutive::closed_form {

UndrainedTriaxial::UndrainedTriaxial(const MccParameters& par, double p0, double pc0, double v0)
    : par_(par), p0_(p0), pc0_(pc0), v0_(v0) {
  if (par.elasticity == Elasticity::Hyperelastic)
    throw std::invalid_argument("UndrainedTriaxial: closed form for hypoelastic forms only");
  if (!(p0 > 0) || !(pc0 >= p0) || !(v0 > 1))
    throw std::invalid_argument("UndrainedTriaxial: need p0 > 0, pc0 >= p0, v0 > 1");
  const double ocr = pc0 / p0;
  if (std::abs(ocr - 2.0) < 1e-9)
    throw std::invalid_argument("UndrainedTriaxial: OCR = 2 yields on the critical state line");
  L_ = (par.lambda - par.kappa) / par.lambda;
  eta_y_ = par.M * std::sqrt(ocr - 1.0);
  // On the critical state line pc = 2 p: 2 = OCR (p0 / p_f)^(1/L).
  p_f_ = p0 * std::pow(0.5 * ocr, L_);
}

double UndrainedTriaxial::shear_modulus(double p) const {
  if (par_.elasticity == Elasticity::ConstantShear) return par_.G;
  const double K = v0_ * p / par_.kappa; // v = v0 throughout: eps_v = 0
  return 1.5 * K * (1.0 - 2.0 * par_.nu) / (1.0 + par_.nu);
}

double UndrainedTriaxial::eps_q_yield() const {
  return q_yield() / (3.0 * shear_modulus(p0_));
}

double UndrainedTriaxial::eps_q_plastic(double eta) const {
  const double M = par_.M;
  const auto F = [M](double x) {
    return std::log(std::abs((M + x) / (M - x))) - 2.0 * std::atan(x / M);
  };
  return par_.kappa * L_ / (v0_ * M) * (F(eta) - F(eta_y_));
}

double UndrainedTriaxial::eps_q_elastic(double eta) const {
  const double p = p0_ * std::pow(pc0_ / p0_ / (1.0 + eta * eta / (par_.M * par_.M)), L_);
  if (par_.elasticity == Elasticity::ConstantShear) return eta * p / (3.0 * par_.G);
  // dq / p = d eta + eta d ln p, d ln p / d eta = -2 L eta / (M^2 + eta^2).
  const double M = par_.M;
  const auto E = [&](double x) { return x - 2.0 * L_ * (x - M * std::atan(x / M)); };
  const double c = 4.5 * (1.0 - 2.0 * par_.nu) / (1.0 + par_.nu);
  return par_.kappa / (c * v0_) * (eta_y_ + E(eta) - E(eta_y_));
}

PathPoint UndrainedTriaxial::at_eta(double eta) const {
  const double M = par_.M;
  const bool ok = dry_side() ? (eta > M && eta <= eta_y_ * (1 + 1e-15))
                             : (eta < M && eta >= eta_y_ * (1 - 1e-15));
  if (!ok) throw std::invalid_argument("UndrainedTriaxial::at_eta: eta outside the yield branch");
  PathPoint r;
  const double s = 1.0 + eta * eta / (M * M);
  r.p = p0_ * std::pow(pc0_ / p0_ / s, L_);
  r.q = eta * r.p;
  r.pc = r.p * s;
  r.v = v0_;
  r.eps_v = 0;
  r.eps_q = eps_q_elastic(eta) + eps_q_plastic(eta);
  r.eps_a = r.eps_q;
  r.u = p0_ + r.q / 3.0 - r.p;
  return r;
}

PathPoint UndrainedTriaxial::at_eps_q(double eps_q) const {
  if (!(eps_q >= 0)) throw std::invalid_argument("UndrainedTriaxial::at_eps_q: eps_q < 0");
  const double ey = eps_q_yield();
  if (eps_q <= ey) { // elastic: p stays p0 (no volumetric strain, uncoupled elasticity)
    PathPoint r;
    r.p = p0_;
    r.q = 3.0 * shear_modulus(p0_) * eps_q;
    r.pc = pc0_;
    r.v = v0_;
    r.eps_q = r.eps_a = eps_q;
    r.u = r.q / 3.0;
    return r;
  }
  // eps_q(eta) grows monotonically from eps_q_yield at eta_y to infinity at eta = M.
  double lo = eta_y_, hi = par_.M;
  for (int i = 0; i < 300 && std::abs(hi - lo) > 4e-16 * par_.M; ++i) {
    const double mid = 0.5 * (lo + hi);
    (at_eta(mid).eps_q < eps_q ? lo : hi) = mid;
  }
  return at_eta(0.5 * (lo + hi));
}

double UndrainedTriaxial::q_at_p(double p) const {
  // pc from kappa ln p + (lambda - kappa) ln pc = const, then q from the yield surface.
  const double pc = pc0_ * std::pow(p0_ / p, par_.kappa / (par_.lambda - par_.kappa));
  if (pc < p) throw std::invalid_argument("UndrainedTriaxial::q_at_p: p outside the path");
  return par_.M * std::sqrt(p * (pc - p));
}

} // namespace clastic::constitutive::closed_form
