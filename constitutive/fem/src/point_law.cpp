// The quadrature-point adapter of the material law (no deal.II here).
#include "clastic/fem/point_law.hpp"

namespace clastic::fem {

using constitutive::Mat6;
using constitutive::MaterialState;
using constitutive::StepResult;
using constitutive::Vec6;

StepResult PointLaw::step(const MaterialState& start, const Vec6& d_eps) const {
  return law_->step(start, d_eps);
}

Mat6 PointLaw::elastic_tangent(const MaterialState& s) const {
  return law_->elastic_tangent(s);
}

MaterialState PointLaw::initial_state(const Vec6& stress, const InitialConfig& init) const {
  return law_->state_from_stress(stress, init.ocr, init.e0);
}

} // namespace clastic::fem
