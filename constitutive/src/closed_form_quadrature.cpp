// Adaptive Gauss-Kronrod quadrature for the closed-form references, and MCC's K0 (one root).
// Written apart from the integrators on purpose: a reference must not share their code.
#include "clastic/constitutive/closed_form.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <stdexcept>

namespace clastic::constitutive::closed_form {

namespace {

// Kronrod 15-point nodes (positive half) and weights, with the embedded Gauss 7-point weights
// (Piessens et al. 1983, QUADPACK qk15).
constexpr std::array<double, 8> xgk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
constexpr std::array<double, 8> wgk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> wg = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Piece {
  double a, b, value, error, scale;
  bool operator<(const Piece& o) const { return error < o.error; }
};

Piece kronrod(const std::function<double(double)>& f, double a, double b) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c);
  double k = wgk[7] * fc, g = wg[3] * fc, scale = wgk[7] * std::abs(fc);
  for (int j = 0; j < 7; ++j) {
    const double f1 = f(c - h * xgk[j]), f2 = f(c + h * xgk[j]);
    k += wgk[j] * (f1 + f2);
    scale += wgk[j] * (std::abs(f1) + std::abs(f2));
    if (j % 2 == 1) g += wg[j / 2] * (f1 + f2); // Gauss nodes are the odd Kronrod ones
  }
  return {a, b, k * h, std::abs((k - g) * h), scale * std::abs(h)};
}

} // namespace

double integrate(const std::function<double(double)>& f, double a, double b, double rel_tol,
                 double abs_tol) {
  if (a == b) return 0.0;
  // Global adaptive subdivision: always split the piece with the largest error estimate, until
  // the summed |K15 - G7| (a pessimistic estimate for smooth integrands) is below tolerance
  // relative to the integral of |f|.
  std::priority_queue<Piece> pieces;
  pieces.push(kronrod(f, a, b));
  double value = pieces.top().value, error = pieces.top().error, scale = pieces.top().scale;
  for (int n = 0; n < 5000; ++n) {
    if (!std::isfinite(value) || !std::isfinite(error))
      throw NumericalError(
          fmt::format("closed-form quadrature on [{}, {}]: non-finite integrand", a, b));
    if (error <= std::max(abs_tol, rel_tol * scale)) return value;
    const Piece worst = pieces.top();
    pieces.pop();
    const double m = 0.5 * (worst.a + worst.b);
    const Piece l = kronrod(f, worst.a, m), r = kronrod(f, m, worst.b);
    value += l.value + r.value - worst.value;
    error += l.error + r.error - worst.error;
    scale += l.scale + r.scale - worst.scale;
    pieces.push(l);
    pieces.push(r);
  }
  throw NumericalError(fmt::format(
      "closed-form quadrature on [{}, {}] did not reach relative tolerance {} (error {})", a, b,
      rel_tol, error / scale));
}

K0Solution k0_normal_compression(const MccParameters& par) {
  if (par.elasticity != Elasticity::ConstantPoisson)
    throw std::invalid_argument("k0_normal_compression: self-similar only for constant nu");
  const double M = par.M, lam = par.lambda, kap = par.kappa, nu = par.nu;
  const double elastic = 2.0 * kap * (1.0 + nu) / (9.0 * (1.0 - 2.0 * nu));
  // g is increasing on (0, M): g(0) = -2 lambda / 3 < 0 and g -> +inf as eta -> M.
  const auto g = [&](double eta) {
    return eta * (elastic + 2.0 * (lam - kap) / (M * M - eta * eta)) - 2.0 * lam / 3.0;
  };
  double lo = 0.0, hi = M;
  for (int i = 0; i < 200 && hi - lo > 1e-16 * M; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0 ? lo : hi) = mid;
  }
  const double eta = 0.5 * (lo + hi);
  return {eta, (3.0 - eta) / (3.0 + 2.0 * eta)};
}

} // namespace clastic::constitutive::closed_form
