// `model: linear_elastic`: isotropic linear elasticity (verification problems of the FE solver:
// patch test, Lame; element tests of the driver itself). No internal variable, no confinement
// needed, no integrator.
#include "clastic/constitutive/model.hpp"

namespace clastic::constitutive {

namespace {

/// sigma = lambda tr(eps) I + 2 mu eps; with engineering shear gamma = 2 eps_ij the shear rows
/// carry mu (not 2 mu).
Mat6 hooke(double E, double nu) {
  const double lam = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double mu = E / (2 * (1 + nu));
  Mat6 C = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      C(i, j) = lam;
    C(i, i) += 2 * mu;
    C(i + 3, i + 3) = mu;
  }
  return C;
}

class LinearElastic final : public Material {
public:
  LinearElastic(double E, double nu) : C_(hooke(E, nu)) {}
  [[nodiscard]] const std::string& model() const override {
    static const std::string name = "linear_elastic";
    return name;
  }
  [[nodiscard]] StepResult step(const MaterialState& start, const Vec6& d_eps) const override {
    StepResult r;
    if (!d_eps.allFinite() || !start.stress.allFinite()) {
      r.status = StepStatus::Failed;
      r.reason = "non-finite strain increment or start state";
      r.state = start;
      return r;
    }
    r.tangent = C_;
    r.state = start;
    r.state.stress = start.stress + C_ * d_eps;
    r.state.eps_e = start.eps_e + d_eps;
    return r;
  }
  [[nodiscard]] Mat6 elastic_tangent(const MaterialState&) const override { return C_; }
  [[nodiscard]] MaterialState state_from_stress(const Vec6& stress, double, double) const override {
    MaterialState s;
    s.stress = stress;
    return s;
  }
  [[nodiscard]] MaterialState isotropic_state(double p0, double, double e0) const override {
    MaterialState s;
    s.stress << p0, p0, p0, 0, 0, 0;
    s.v = 1 + e0;
    return s;
  }
  [[nodiscard]] const std::vector<InternalVariable>& internals() const override {
    static const std::vector<InternalVariable> none;
    return none;
  }
  [[nodiscard]] bool needs_confinement() const override { return false; }

private:
  Mat6 C_;
};

const ParamTable& linear_elastic_param_table() {
  static const ParamTable t(
      "material (linear_elastic)",
      "`material: {model: linear_elastic}`: isotropic linear elasticity "
      "(verification problems: patch test, Lame).",
      {
          choice("model", material_model_names(), "linear_elastic", "material model"),
          positive("E", "Pa", 1e8, "Young's modulus"),
          real("nu", "-", 0.25, -1.0, 0.5, "Poisson ratio", true, true),
      });
  return t;
}

} // namespace

MaterialModel linear_elastic_model() {
  MaterialModel m;
  m.name = "linear_elastic";
  m.doc = "isotropic linear elasticity (verification problems)";
  m.table = &linear_elastic_param_table;
  m.uses_integrator = false;
  m.build = [](const ParamValues& v, const StepOptions&) -> MaterialPtr {
    return std::make_shared<LinearElastic>(v.real("E"), v.real("nu"));
  };
  return m;
}

} // namespace clastic::constitutive
