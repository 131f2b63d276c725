// Internal to the Cam Clay models of the registry (not installed): the Material around the MCC
// kernel that `mcc` and `breakage_cam_clay` share (model.hpp).
#pragma once

#include "clastic/constitutive/breakage.hpp"
#include "clastic/constitutive/model.hpp"

#include <optional>

namespace clastic::constitutive::detail {

class CamClayMaterial final : public Material {
public:
  /// Plain MCC (`breakage` empty: one internal variable, pc) or breakage Cam Clay (pc, B).
  CamClayMaterial(std::string model, const MccParameters& par, const StepOptions& opt,
                  std::optional<BreakageLaw> breakage);

  [[nodiscard]] const std::string& model() const override { return model_; }
  [[nodiscard]] StepResult step(const MaterialState& start, const Vec6& d_eps) const override;
  [[nodiscard]] Mat6 elastic_tangent(const MaterialState& s) const override;
  [[nodiscard]] MaterialState state_from_stress(const Vec6& stress, double ocr,
                                                double e0) const override;
  [[nodiscard]] MaterialState isotropic_state(double p0, double pc0, double e0) const override;
  [[nodiscard]] const std::vector<InternalVariable>& internals() const override {
    return internals_;
  }

private:
  std::string model_;
  BreakageCamClayParameters par_; ///< breakage unused when !with_breakage_
  StepOptions opt_;
  bool with_breakage_;
  std::vector<InternalVariable> internals_;
};

} // namespace clastic::constitutive::detail
