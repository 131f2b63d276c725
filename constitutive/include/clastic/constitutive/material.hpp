// The material-point contract (style guide point 1): a pure step function.
//
// Given the state at the start of a step and a strain increment, a model returns the stress,
// the consistent tangent, the new state and a status. No hidden state, no printing, no
// exceptions out of step(); the caller (element-test driver, FE solver) owns sub-stepping and
// cut-backs.
//
// Conventions (docs/constitutive.md):
//  - compression positive for stress and strain;
//  - 3-D tensors in Voigt order xx, yy, zz, yz, xz, xy; strain with engineering shear
//    (gamma = 2 eps_ij), so that stress . strain is the work density;
//  - p = tr(sigma) / 3, q = sqrt(3/2 s:s), eps_v = tr(eps), eps_q = sqrt(2/3 e:e);
//  - specific volume v = 1 + e follows the logarithmic volumetric strain,
//    v = v_start * exp(-d eps_v) over a step, so that the normal compression and swelling lines
//    are straight in v - ln p exactly (Muir Wood 1990, ch. 4);
//  - SI units (Pa). Results are unit-invariant: scaling every stress-like input by c scales
//    every stress-like output by c.
#pragma once

#include <Eigen/Core>

#include <array>

namespace clastic::constitutive {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Room for a model's internal variables in MaterialState (model.hpp names them).
inline constexpr int kMaxInternal = 4;

/// History carried from step to step at a material point.
struct MaterialState {
  Vec6 stress = Vec6::Zero(); ///< effective stress [Pa]
  Vec6 eps_e = Vec6::Zero();  ///< elastic strain (hyperelastic form derives stress from it)
  Vec6 eps_p = Vec6::Zero();  ///< accumulated plastic strain
  /// The model's internal variables in the order of its Material::internals() (model.hpp):
  /// pc for MCC, pc and breakage for breakage Cam Clay; unused slots stay 0. Drivers and the FE
  /// history carry them without knowing what they mean.
  std::array<double, kMaxInternal> internal{};
  double v = 2; ///< specific volume 1 + e
};

enum class StepStatus {
  Ok,     ///< converged; stress, tangent and state are valid
  Cut,    ///< not accepted: retry with the strain increment scaled by cut_factor (< 1)
  Failed, ///< cannot be integrated from this state; reason says why
};

struct StepResult {
  StepStatus status = StepStatus::Ok;
  double cut_factor = 1;       ///< for Cut: suggested scale of the increment, in (0, 1)
  const char* reason = "";     ///< static text for Cut / Failed (no allocation)
  MaterialState state;         ///< new state (valid only when Ok)
  Mat6 tangent = Mat6::Zero(); ///< consistent tangent d sigma / d eps (valid only when Ok)
  bool plastic = false;        ///< the step ended on the yield surface
  int iterations = 0;          ///< local Newton iterations (implicit)
  int substeps = 0;            ///< substeps (explicit), including rejected ones
};

/// Invariants of a Voigt stress or strain.
double mean_stress(const Vec6& s);
double deviator_q(const Vec6& s);
double volumetric_strain(const Vec6& e);
double shear_strain(const Vec6& e);

} // namespace clastic::constitutive
