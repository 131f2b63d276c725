// Declared parameters of Modified Cam Clay and its integrators (docs/parameters.md).
#include "clastic/constitutive/mcc.hpp"

#include "clastic/core/error.hpp"

#include <limits>

namespace clastic::constitutive {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

const ParamTable& mcc_param_table() {
  static const ParamTable t(
      "material",
      "Modified Cam Clay (Roscoe & Burland 1968). Defaults are a crushable sand at MPa "
      "pressures: M from phi_cs = 31 deg (seed paper), lambda and kappa of the order reported "
      "for crushable sands in e - ln p.",
      {
          choice("model", {"mcc"}, "mcc", "material model"),
          real("M", "-", 1.25, 0.0, 3.0, "critical state stress ratio q/p in compression", true),
          real("lambda", "-", 0.2, 0.0, 2.0, "slope of the normal compression line in v - ln p",
               true),
          real("kappa", "-", 0.02, 0.0, 2.0, "slope of unload-reload lines in v - ln p", true),
          choice("elasticity", {"constant_poisson", "constant_shear", "hyperelastic"},
                 "constant_poisson",
                 "elastic law: K = v p / kappa with constant nu or constant G, or the "
                 "energy-conserving Houlsby (1985) potential"),
          real("nu", "-", 0.25, -1.0, 0.5, "Poisson ratio (elasticity: constant_poisson)", true,
               true),
          positive("G", "Pa", 5e7, "shear modulus (elasticity: constant_shear)"),
          positive("g_ratio", "-", 50.0,
                   "Houlsby (1985) potential: G = g_ratio p_bar, p_bar = p_ref exp(eps_v^e / "
                   "kappa*) (elasticity: hyperelastic)"),
          positive("kappa_star", "-", 0.01,
                   "Houlsby (1985) potential: d eps_v^e / d ln p at q = 0, the unload-reload "
                   "slope in ln v - ln p (Butterfield 1979), about kappa / v (elasticity: "
                   "hyperelastic)"),
          positive("p_floor", "Pa", 1.0,
                   "smallest mean stress carried (tension/apex policy, docs/constitutive.md)"),
          positive("pc_floor", "Pa", 2.0,
                   "softening floor on the preconsolidation pressure; must exceed p_floor"),
      });
  return t;
}

MccParameters mcc_parameters_from(const ParamValues& v) {
  MccParameters p;
  p.M = v.real("M");
  p.lambda = v.real("lambda");
  p.kappa = v.real("kappa");
  v.require(p.lambda > p.kappa, "lambda", "must exceed kappa",
            "lambda > kappa (= " + std::to_string(p.kappa) + ")");
  const auto& el = v.text("elasticity");
  p.elasticity = el == "constant_poisson" ? Elasticity::ConstantPoisson
                 : el == "constant_shear" ? Elasticity::ConstantShear
                                          : Elasticity::Hyperelastic;
  // A parameter that the chosen elasticity does not use is an error, never silently ignored.
  const auto only_for = [&](const char* name, Elasticity e, const char* e_name) {
    v.require(!v.given(name) || p.elasticity == e, name, "not used by elasticity: " + el,
              std::string("remove it, or set elasticity: ") + e_name);
  };
  only_for("nu", Elasticity::ConstantPoisson, "constant_poisson");
  only_for("G", Elasticity::ConstantShear, "constant_shear");
  only_for("g_ratio", Elasticity::Hyperelastic, "hyperelastic");
  only_for("kappa_star", Elasticity::Hyperelastic, "hyperelastic");
  p.nu = v.real("nu");
  p.G = v.real("G");
  p.g_ratio = v.real("g_ratio");
  p.p_floor = v.real("p_floor");
  p.kappa_star = v.real("kappa_star");
  p.pc_floor = v.real("pc_floor");
  // The apex state p_floor I must lie inside the smallest ellipse (docs/constitutive.md).
  v.require(p.pc_floor > p.p_floor, "pc_floor", "must exceed p_floor",
            "pc_floor > p_floor (= " + std::to_string(p.p_floor) + ")");
  return p;
}

const ParamTable& integrator_param_table() {
  static const ParamTable t(
      "integrator", "Stress integration at the material point (docs/constitutive.md).",
      {
          choice("method", {"implicit", "explicit"}, "implicit",
                 "implicit closest-point return (Borja & Lee 1990) or explicit modified Euler "
                 "with error control (Sloan et al. 2001)"),
          real("tolerance", "-", 1e-8, 1e-14, 0.1,
               "explicit: relative local error STOL; implicit: relative residual tolerance",
               true, false),
          integer("max_iterations", 25, 1, 1000, "implicit: local Newton iterations"),
          integer("max_substeps", 100000, 1, 100000000, "explicit: substeps before failing"),
          real("drift_tolerance", "-", 1e-9, 1e-15, 1e-2,
               "explicit: accepted |f| / (M pc)^2 after drift correction", true, false),
      });
  return t;
}

StepOptions step_options_from(const ParamValues& v) {
  StepOptions o;
  o.integrator = v.text("method") == "implicit" ? Integrator::Implicit : Integrator::Explicit;
  o.tolerance = v.real("tolerance");
  o.max_iterations = static_cast<int>(v.integer("max_iterations"));
  o.max_substeps = static_cast<int>(v.integer("max_substeps"));
  o.drift_tolerance = v.real("drift_tolerance");
  return o;
}

} // namespace clastic::constitutive
