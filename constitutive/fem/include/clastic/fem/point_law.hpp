// The material law as seen from a quadrature point: a pure step function (material.hpp)
// selected once from the configuration. The FE code never looks inside: it hands the committed
// state and the strain increment over and receives stress, consistent tangent, the trial state
// and a status. Compression positive, Voigt xx yy zz yz xz xy with engineering shear.
#pragma once

#include "clastic/constitutive/material.hpp"
#include "clastic/fem/config.hpp"

namespace clastic::fem {

class PointLaw {
public:
  explicit PointLaw(const MaterialConfig& cfg) : cfg_(cfg) {}

  /// One step from `start` by `d_eps`: mcc_step for MCC, Hooke's law for linear_elastic.
  [[nodiscard]] constitutive::StepResult step(const constitutive::MaterialState& start,
                                              const constitutive::Vec6& d_eps) const;

  /// The state at a point with initial stress `stress` (compression positive). For MCC the
  /// yield ellipse through the stress, scaled by `ocr`, sets pc: pc = ocr (p + q^2 / (M^2 p)).
  [[nodiscard]] constitutive::MaterialState initial_state(const constitutive::Vec6& stress,
                                                          const InitialConfig& init) const;

  /// Tangent at a state without a step (the elastic tangent; Hooke's matrix).
  [[nodiscard]] constitutive::Mat6 elastic_tangent(const constitutive::MaterialState& s) const;

  /// Isotropic linear elastic matrix for engineering-shear Voigt strains.
  static constitutive::Mat6 hooke(double E, double nu);

private:
  MaterialConfig cfg_;
};

} // namespace clastic::fem
