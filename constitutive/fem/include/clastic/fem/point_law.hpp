// The material law as seen from a quadrature point: a pure step function (material.hpp) of a
// material built once through the registry (model.hpp). The FE code never looks inside: it
// hands the committed state and the strain increment over and receives stress, consistent
// tangent, the trial state and a status. Compression positive, Voigt xx yy zz yz xz xy with
// engineering shear.
#pragma once

#include "clastic/constitutive/model.hpp"
#include "clastic/fem/config.hpp"

namespace clastic::fem {

class PointLaw {
public:
  explicit PointLaw(const MaterialConfig& cfg) : law_(cfg.law) {}

  /// One step from `start` by `d_eps`: the material's step function.
  [[nodiscard]] constitutive::StepResult step(const constitutive::MaterialState& start,
                                              const constitutive::Vec6& d_eps) const;

  /// The state at a point with initial stress `stress` (compression positive): for the Cam Clay
  /// models the yield ellipse through the stress, scaled by `ocr`, sets pc (Material).
  [[nodiscard]] constitutive::MaterialState initial_state(const constitutive::Vec6& stress,
                                                          const InitialConfig& init) const;

  /// Tangent at a state without a step (the elastic tangent).
  [[nodiscard]] constitutive::Mat6 elastic_tangent(const constitutive::MaterialState& s) const;

  /// The material's internal variables (records and VTU fields carry each by name).
  [[nodiscard]] const std::vector<constitutive::InternalVariable>& internals() const {
    return law_->internals();
  }

private:
  constitutive::MaterialPtr law_;
};

} // namespace clastic::fem
