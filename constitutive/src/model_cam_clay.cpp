// The Material of the Cam Clay models (model_cam_clay.hpp).
#include "model_cam_clay.hpp"

#include <algorithm>

namespace clastic::constitutive::detail {

CamClayMaterial::CamClayMaterial(std::string model, const MccParameters& par,
                                 const StepOptions& opt, std::optional<BreakageLaw> breakage)
    : model_(std::move(model)), opt_(opt), with_breakage_(breakage.has_value()) {
  par_.cam_clay = par;
  if (breakage) par_.breakage = *breakage;
  internals_.push_back({"pc", "Pa", "preconsolidation pressure (size of the yield ellipse)"});
  if (with_breakage_) internals_.push_back({"breakage", "-", "fraction of bonds broken, B"});
}

StepResult CamClayMaterial::step(const MaterialState& start, const Vec6& d_eps) const {
  return with_breakage_ ? breakage_cam_clay_step(par_, opt_, start, d_eps)
                        : mcc_step(par_.cam_clay, opt_, start, d_eps);
}

Mat6 CamClayMaterial::elastic_tangent(const MaterialState& s) const {
  return mcc_elastic_tangent(par_.cam_clay, s);
}

MaterialState CamClayMaterial::state_from_stress(const Vec6& stress, double ocr, double e0) const {
  const double p = mean_stress(stress);
  const double q = deviator_q(stress);
  const double M = yield_ratio(par_.cam_clay);
  // The ellipse f = q^2 - M^2 p (pc - p) = 0 through (p, q) has pc = p + q^2 / (M^2 p).
  const double pc = ocr * (p + q * q / (M * M * p));
  MaterialState s = mcc_state_from_stress(par_.cam_clay, stress, pc, 1 + e0);
  if (with_breakage_) breakage_of(s) = breakage_at(par_.breakage, pc_of(s));
  return s;
}

MaterialState CamClayMaterial::isotropic_state(double p0, double pc0, double e0) const {
  return with_breakage_ ? breakage_cam_clay_isotropic_state(par_, p0, pc0, e0)
                        : mcc_isotropic_state(par_.cam_clay, p0, pc0 / p0, e0);
}

} // namespace clastic::constitutive::detail
