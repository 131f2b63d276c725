// The quadrature-point adapter of the material law (no deal.II here).
#include "clastic/fem/point_law.hpp"

#include "clastic/constitutive/mcc.hpp"

#include <algorithm>

namespace clastic::fem {

using constitutive::Mat6;
using constitutive::MaterialState;
using constitutive::StepResult;
using constitutive::Vec6;

Mat6 PointLaw::hooke(double E, double nu) {
  // sigma = lambda tr(eps) I + 2 mu eps; with engineering shear gamma = 2 eps_ij the shear
  // rows carry mu (not 2 mu).
  const double lam = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double mu = E / (2 * (1 + nu));
  Mat6 C = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) C(i, j) = lam;
    C(i, i) += 2 * mu;
    C(i + 3, i + 3) = mu;
  }
  return C;
}

StepResult PointLaw::step(const MaterialState& start, const Vec6& d_eps) const {
  if (cfg_.kind == MaterialKind::Mcc)
    return constitutive::mcc_step(cfg_.mcc, cfg_.integrator, start, d_eps);
  StepResult r;
  r.tangent = hooke(cfg_.E, cfg_.nu);
  r.state = start;
  r.state.stress = start.stress + r.tangent * d_eps;
  r.state.eps_e = start.eps_e + d_eps;
  return r;
}

Mat6 PointLaw::elastic_tangent(const MaterialState& s) const {
  if (cfg_.kind == MaterialKind::Mcc) return constitutive::mcc_elastic_tangent(cfg_.mcc, s);
  return hooke(cfg_.E, cfg_.nu);
}

MaterialState PointLaw::initial_state(const Vec6& stress, const InitialConfig& init) const {
  if (cfg_.kind == MaterialKind::LinearElastic) {
    MaterialState s;
    s.stress = stress;
    return s;
  }
  const double p = constitutive::mean_stress(stress);
  const double q = constitutive::deviator_q(stress);
  const double M = cfg_.mcc.M;
  // The ellipse f = q^2 - M^2 p (pc - p) = 0 through (p, q) has pc = p + q^2 / (M^2 p).
  const double pc = init.ocr * (p + q * q / (M * M * p));
  return constitutive::mcc_state_from_stress(cfg_.mcc, stress, pc, 1 + init.e0);
}

} // namespace clastic::fem
