// The element-test driver: a material point taken along laboratory paths (docs/element-test.md).
//
// Each increment of a stage is fixed by six conditions on the stress and strain at its end,
//   g_i(sigma, eps) = g_i(stage start) + f * change_i,   f the fraction of the stage done,
// with g_i a linear form a_i . sigma + b_i . eps (a stress component, p, q, a strain component,
// eps_v, eps_q, eps_v = 0 for undrained) or the stress ratio eta = q / p. A stage holds five of
// them at their start value and drives one to its target (mixed stages prescribe all six), so
// strain control, stress control and their mixtures are one mechanism. The unknown is the strain
// increment (6 components); Newton on the conditions uses the step function's consistent tangent
// (d g / d eps = a^T D + b^T), and an increment that the material cuts or fails, that does not
// converge, or that needs more than max_strain_increment, is halved and retried. A stage whose
// increment cannot be solved after max_cuts halvings stops with a status and a message (under
// stress control near the critical state this is the expected outcome, not a divergence).
//
// Axes: x (Voigt 0) is the axial direction of triaxial and oedometric stages, y and z are
// lateral; principal-axis stages keep the shear strains zero. Triaxial invariants use
// q = s_x - (s_y + s_z) / 2 and eps_q = 2/3 (e_x - (e_y + e_z) / 2), signed, which equal
// sqrt(3 J2) and sqrt(2/3 e:e) with the sign of compression when y and z are alike.
#pragma once

#include "clastic/constitutive/material.hpp"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace clastic {
class Log;
}

namespace clastic::constitutive {

class Material;

/// The material as the driver sees it: the pure step function of material.hpp.
using StepFunction = std::function<StepResult(const MaterialState&, const Vec6&)>;

/// What a stage drives to. Stress-like targets are absolute values; strain targets are changes
/// over the stage.
enum class Target { P, Q, Eta, SigmaA, EpsA, EpsV, EpsQ };

/// One condition g(sigma, eps) = g(start) + f * change (see the file comment).
struct Condition {
  Vec6 a = Vec6::Zero(); ///< weights on the stress [1/Pa scale of g]
  Vec6 b = Vec6::Zero(); ///< weights on the strain
  bool eta = false;      ///< g = q / p instead of the linear form
  double value = 0;      ///< change over the stage, or the end value when `absolute`
  bool absolute = false;
  [[nodiscard]] bool on_stress() const { return eta || a.cwiseAbs().sum() > 0; }
};

enum class StageKind {
  Isotropic,
  Oedometric,
  DrainedTriaxial,
  UndrainedTriaxial,
  ConstantP,
  StressPath,
  Mixed,
  SimpleShear
};

struct Stage {
  StageKind kind = StageKind::Mixed;
  std::string name; ///< input name of the kind, e.g. "drained_triaxial"
  std::string goal; ///< what it drives to, for messages, e.g. "eps_a change 0.1"
  std::array<Condition, 6> conditions;
  int increments = 100;   ///< nominal increments (more where the driver cuts)
  bool undrained = false; ///< track the excess pore pressure u (constant total lateral stress)
};

/// Stages on principal axes (shear strains held at zero). `until` must be one the kind allows
/// (docs/element-test.md); std::invalid_argument otherwise.
Stage isotropic_stage(Target until, double value, int increments);        ///< p or eps_v
Stage oedometric_stage(Target until, double value, int increments);       ///< eps_a, p, q, sigma_a
Stage drained_triaxial_stage(Target until, double value, int increments); ///< constant cell stress
Stage undrained_triaxial_stage(Target until, double value, int increments); ///< eps_v = 0
Stage constant_p_stage(Target until, double value, int increments);
Stage stress_path_stage(double slope_dq_dp, Target until, double value, int increments);
/// Each of the 3 principal axes (or all 6 Voigt components) strain- or stress-controlled,
/// `change` the change of that strain or stress component over the stage.
Stage mixed_stage(const std::vector<bool>& stress_controlled, const std::vector<double>& change,
                  int increments);
/// Simple shear in the x-y plane, normal x: gamma_xy changes by `gamma`, e_y = e_z = 0, the
/// normal held at constant height (e_x = 0) or constant normal stress.
Stage simple_shear_stage(double gamma, bool constant_normal_stress, int increments);

/// The name of a target as in the input files and the glossary ("p", "eps_a", ...).
const char* target_name(Target t);

struct DriverOptions {
  double tolerance = 1e-9;            ///< |g_i - goal_i| relative to the scale of g_i
  int max_iterations = 25;            ///< Newton iterations per increment
  int max_cuts = 30;                  ///< halvings of one increment before the stage stops
  double max_strain_increment = 0.05; ///< largest strain component change per increment
};

/// One accepted increment (row 0 of a result is the initial state).
struct ElementStep {
  int stage = -1; ///< stage index, -1 for the initial state
  Vec6 sigma = Vec6::Zero();
  Vec6 eps = Vec6::Zero();                     ///< total strain since the start of the test
  std::array<double, kMaxInternal> internal{}; ///< the material's internal variables (pc, ...)
  double v = 0;
  double u = 0; ///< excess pore pressure generated in an undrained stage (0 when drained)
  bool plastic = false;
  int iterations = 0; ///< driver Newton iterations (material calls) of the accepted try
  int material_iterations = 0;
  int substeps = 0;
  int cuts = 0; ///< halvings before this increment was accepted
};

enum class StageStatus { Completed = 0, Stalled = 1, Failed = 2 };

struct StageReport {
  std::string name, goal;
  StageStatus status = StageStatus::Completed;
  std::string message; ///< why it stopped, when it did not complete
  int first_step = 0;  ///< index of its first row in ElementTestResult::steps
  int n_steps = 0;
};

struct ElementTestResult {
  std::vector<std::string> internal_names; ///< glossary names of ElementStep::internal[0..]
  std::vector<ElementStep> steps;
  std::vector<StageReport> stages;
  MaterialState final_state;
  long evaluations = 0; ///< step-function calls
  [[nodiscard]] bool completed() const;
};

/// Runs the stages in order from `initial`; a stage that cannot go on ends the run (later stages
/// are not attempted) and its report says why. Never throws for material trouble; `log` (may be
/// null) gets a progress line. `internal_names` name the state's internal variables that the
/// rows carry as series (at most kMaxInternal).
ElementTestResult run_element_test(const StepFunction& material, const MaterialState& initial,
                                   const std::vector<Stage>& stages, const DriverOptions& options,
                                   const Log* log = nullptr,
                                   const std::vector<std::string>& internal_names = {});
/// The same with a material of the registry (model.hpp): its internal variables become series.
ElementTestResult run_element_test(const Material& material, const MaterialState& initial,
                                   const std::vector<Stage>& stages, const DriverOptions& options,
                                   const Log* log = nullptr);

/// Output columns by glossary name (p, q, eta, u, eps_v, eps_q, eps_a, eps_r, sigma_a, sigma_r,
/// k0, e, v, the material's internal variables (pc, breakage, ...), sigma_1..3 and eps_1..3
/// (principal values, descending), yielding, iterations, substeps, cuts, step, stage) of a
/// result; element_test_series throws std::invalid_argument for other names.
std::vector<std::string> element_test_series_names(const ElementTestResult& r);
std::vector<double> element_test_series(const ElementTestResult& r, const std::string& name);

} // namespace clastic::constitutive
