// Straight drained stress paths of Modified Cam Clay (closed_form.hpp): exact volume, shear
// strain by quadrature of the rate equations (Muir Wood 1990 sec. 4.4-4.6; the same route as
// Peric et al. 2006 for proportional drained paths, with v kept variable).
#include "clastic/constitutive/closed_form.hpp"

#include "clastic/core/error.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace clastic::constitutive::closed_form {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

// Smallest positive root of A t^2 + B t + C = 0 with A > 0, C <= 0 (start inside or on f = 0),
// or 0 when the path leaves the surface at once.
double exit_root(double A, double B, double C) {
  const double disc = std::sqrt(std::max(0.0, B * B - 4 * A * C));
  const double t = B >= 0 ? 2 * C / (-B - disc) : (-B + disc) / (2 * A);
  return std::max(0.0, std::isfinite(t) ? t : 0.0);
}
} // namespace

DrainedStressPath::DrainedStressPath(const MccParameters& par, double p0, double q0, double pc0,
                                     double v0, double a, double b)
    : par_(par), p0_(p0), q0_(q0), pc0_(pc0), v0_(v0), a_(a), b_(b) {
  if (par.elasticity == Elasticity::Hyperelastic)
    throw std::invalid_argument("DrainedStressPath: closed form for hypoelastic forms only");
  if (!(p0 > 0) || !(v0 > 1) || (a == 0 && b == 0))
    throw std::invalid_argument("DrainedStressPath: need p0 > 0, v0 > 1, a direction");
  const double M2 = par.M * par.M;
  const double f0 = q0 * q0 - M2 * p0 * (pc0 - p0);
  if (f0 > 1e-12 * M2 * pc0 * pc0)
    throw std::invalid_argument("DrainedStressPath: start outside the yield surface");
  // f(t) = (q0 + b t)^2 - M^2 (p0 + a t)(pc0 - p0 - a t), a quadratic in t.
  t_y_ = exit_root(b * b + M2 * a * a, 2 * q0 * b - M2 * a * (pc0 - 2 * p0), std::min(f0, 0.0));
  // First |eta| = M: q0 + b t = +-M (p0 + a t).
  t_cs_ = inf;
  for (const double s : {1.0, -1.0}) {
    const double den = b - s * par.M * a;
    if (den == 0) continue;
    const double t = (s * par.M * p0 - q0) / den;
    if (t > 0 && t < t_cs_) {
      t_cs_ = t;
      cs_sign_ = s;
    }
  }
  if (a < 0 && -p0 / a < t_cs_) { // p reaches 0 first: no state there either
    t_cs_ = -p0 / a;
    cs_sign_ = 0;
  }
}

double DrainedStressPath::t_at_p(double p) const {
  return (p - p0_) / a_;
}
double DrainedStressPath::t_at_q(double q) const {
  return (q - q0_) / b_;
}
double DrainedStressPath::t_at_eta(double eta) const {
  return (eta * p0_ - q0_) / (b_ - eta * a_);
}

double DrainedStressPath::pc_at(double t) const {
  if (t <= t_y_) return pc0_;
  const double p = p0_ + a_ * t, q = q0_ + b_ * t;
  return p + q * q / (par_.M * par_.M * p);
}

double DrainedStressPath::v_at(double t) const {
  // dv = -kappa d ln p - (lambda - kappa) d ln pc, exactly integrable.
  const double p = p0_ + a_ * t;
  return v0_ - par_.kappa * std::log(p / p0_) -
         (par_.lambda - par_.kappa) * std::log(pc_at(t) / pc0_);
}

PathPoint DrainedStressPath::at(double t) const {
  if (!(t >= 0) || !(t < t_cs_))
    throw std::invalid_argument("DrainedStressPath::at: t outside [0, t_critical)");
  const double M2 = par_.M * par_.M;
  const double lk = par_.lambda - par_.kappa;
  // d pc / dt on the surface: the path must harden there (stress control cannot follow
  // softening, and a decreasing pc would mean elastic unloading, not this branch).
  const auto dpc_dt = [&](double s) {
    const double p = p0_ + a_ * s, q = q0_ + b_ * s;
    return a_ + (2 * q * b_ * p - q * q * a_) / (M2 * p * p);
  };
  if (t > t_y_ && !(dpc_dt(t) > 0))
    throw std::invalid_argument("DrainedStressPath::at: the path softens (not a hardening path)");

  PathPoint r;
  r.p = p0_ + a_ * t;
  r.q = q0_ + b_ * t;
  r.pc = pc_at(t);
  r.v = v_at(t);
  r.eps_v = std::log(v0_ / r.v);

  // Elastic shear strain: d eps_q^e = b dt / (3 G).
  double eq_e = 0;
  if (par_.elasticity == Elasticity::ConstantShear) {
    eq_e = (r.q - q0_) / (3.0 * par_.G);
  } else if (b_ != 0) {
    const double c = 4.5 * (1.0 - 2.0 * par_.nu) / (1.0 + par_.nu); // 3 G = c K
    const auto rate = [&](double s) { return b_ * par_.kappa / (c * v_at(s) * (p0_ + a_ * s)); };
    // v has a kink at first yield: integrate the two smooth pieces apart.
    const double tk = std::min(t, t_y_);
    eq_e = integrate(rate, 0.0, tk) + (t > tk ? integrate(rate, tk, t) : 0.0);
  }
  // Plastic shear strain: d eps_q^p = 2 eta / (M^2 - eta^2) (lambda - kappa) / v d ln pc.
  // Near the critical state M^2 - eta^2 cancels catastrophically in t; integrate instead in the
  // distance r = t_cs - t, where s M p - q = (b - s M a) r exactly (s = +-1 the sign of eta
  // there), so M^2 - eta^2 = (s d / p)(2 M - s d / p) with d = (b - s M a) r keeps full precision
  // up to the log singularity at r = 0.
  double eq_p = 0;
  if (t > t_y_) {
    const double sg = cs_sign_;
    const auto rate = [&](double s, double m2_minus_eta2) {
      const double p = p0_ + a_ * s, q = q0_ + b_ * s, eta = q / p;
      const double pc = p + q * q / (M2 * p);
      return 2 * eta / m2_minus_eta2 * lk / v_at(s) * dpc_dt(s) / pc;
    };
    if (sg != 0) {
      eq_p = integrate(
          [&](double dist) {
            const double s = t_cs_ - dist, p = p0_ + a_ * s;
            const double dp = sg * (b_ - sg * par_.M * a_) * dist / p; // M - sg eta
            return rate(s, dp * (2 * par_.M - dp));
          },
          t_cs_ - t, t_cs_ - t_y_, 1e-12);
    } else {
      eq_p = integrate(
          [&](double s) {
            const double eta = (q0_ + b_ * s) / (p0_ + a_ * s);
            return rate(s, M2 - eta * eta);
          },
          t_y_, t, 1e-12);
    }
  }
  r.eps_q = eq_e + eq_p;
  r.eps_a = r.eps_v / 3.0 + r.eps_q;
  return r;
}

} // namespace clastic::constitutive::closed_form
