// The element-test driver: Newton on the six stage conditions per increment, with cut-backs
// (element_test.hpp). The material is only ever called through the pure step function, from the
// state at the start of the increment.
#include "clastic/constitutive/element_test.hpp"
#include "clastic/constitutive/model.hpp"

#include "clastic/core/log.hpp"

#include <Eigen/LU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace clastic::constitutive {

namespace {

constexpr double third = 1.0 / 3.0;

double p_of(const Vec6& s) {
  return third * (s[0] + s[1] + s[2]);
}
double q_of(const Vec6& s) {
  return s[0] - 0.5 * (s[1] + s[2]);
}

double eval(const Condition& c, const Vec6& sigma, const Vec6& eps) {
  if (c.eta) return q_of(sigma) / p_of(sigma);
  return c.a.dot(sigma) + c.b.dot(eps);
}

// d g / d sigma and d g / d eps.
void gradient(const Condition& c, const Vec6& sigma, Vec6& gs, Vec6& ge) {
  if (c.eta) {
    const double p = p_of(sigma), eta = q_of(sigma) / p;
    gs << (1.0 - eta * third) / p, (-0.5 - eta * third) / p, (-0.5 - eta * third) / p, 0, 0, 0;
    ge.setZero();
  } else {
    gs = c.a;
    ge = c.b;
  }
}

struct Attempt {
  bool ok = false;
  StepResult result;
  Vec6 d_eps = Vec6::Zero();
  int iterations = 0;
  std::string reason;
  double cut_factor = 0.5;
};

// Residuals R_i = g_i - goal_i and the Jacobian d R / d (d eps) = a_i^T D + b_i^T. Convergence
// is judged on each residual over its natural scale (stress rows by the stress magnitude, strain
// rows by the strain increment); the linear solve equilibrates the rows instead, since rows in
// Pa and rows in strain differ by the stiffness (about 1e9).
struct Linearised {
  Vec6 r;
  Mat6 j;
  double merit = 0; // max_i |R_i| / scale_i
};

Linearised linearise(const std::array<Condition, 6>& cond, const std::array<double, 6>& goal,
                     const Vec6& sigma_start, const Vec6& eps_n, const Vec6& x, const Vec6& sigma,
                     const Mat6& D) {
  Linearised out;
  const double s_scale =
      std::max({sigma_start.cwiseAbs().maxCoeff(), sigma.cwiseAbs().maxCoeff(), 1e-300});
  // Strain rows: relative to the increment, with a floor at the round-off of the total strain.
  const double e_scale =
      std::max({x.cwiseAbs().maxCoeff(), 1e-6 * eps_n.cwiseAbs().maxCoeff(), 1e-300});
  const Vec6 eps = eps_n + x;
  for (int i = 0; i < 6; ++i) {
    Vec6 gs, ge;
    gradient(cond[i], sigma, gs, ge);
    const double scale = gs.cwiseAbs().sum() * s_scale + ge.cwiseAbs().sum() * e_scale;
    out.r[i] = eval(cond[i], sigma, eps) - goal[i];
    out.j.row(i) = gs.transpose() * D + ge.transpose();
    out.merit = std::max(out.merit, std::abs(out.r[i]) / scale);
  }
  return out;
}

// Solves J dx = -R with equilibrated rows; false when J is singular.
bool newton_step(const Linearised& lin, Vec6& dx) {
  Mat6 j = lin.j;
  Vec6 r = lin.r;
  for (int i = 0; i < 6; ++i) {
    const double s = j.row(i).cwiseAbs().maxCoeff();
    if (!(s > 0) || !std::isfinite(s)) return false;
    j.row(i) /= s;
    r[i] /= s;
  }
  Eigen::FullPivLU<Mat6> lu(j);
  if (!lu.isInvertible()) return false;
  dx = lu.solve(-r);
  return dx.allFinite();
}

Attempt solve_increment(const StepFunction& material, const MaterialState& start, const Vec6& eps_n,
                        const std::array<Condition, 6>& cond, const std::array<double, 6>& goal,
                        const Mat6& D_predict, const DriverOptions& opt, long& evaluations) {
  Attempt a;
  const auto fail = [&](std::string why, double cut) {
    a.ok = false;
    a.reason = std::move(why);
    a.cut_factor = cut;
    return a;
  };
  // Predictor: the conditions linearised at the start with the last known tangent.
  Linearised lin =
      linearise(cond, goal, start.stress, eps_n, Vec6::Zero(), start.stress, D_predict);
  Vec6 dx;
  if (!newton_step(lin, dx))
    return fail("the stage conditions are singular for this material", 0.5);
  Vec6 x = dx, x_base = Vec6::Zero();
  double merit_base = std::numeric_limits<double>::infinity(), alpha = 1.0;
  int backtracks = 0;

  for (int it = 1; it <= opt.max_iterations; ++it) {
    a.iterations = it;
    if (!x.allFinite()) return fail("the Newton update is not finite", 0.5);
    if (x.cwiseAbs().maxCoeff() > opt.max_strain_increment)
      return fail(fmt::format("the increment needs a strain change above "
                              "max_strain_increment = {}",
                              opt.max_strain_increment),
                  0.5);
    StepResult r = material(start, x);
    ++evaluations;
    if (r.status != StepStatus::Ok) {
      const double cut = r.status == StepStatus::Cut ? std::clamp(r.cut_factor, 0.05, 0.9) : 0.5;
      return fail(fmt::format("material: {}", r.reason), cut);
    }
    lin = linearise(cond, goal, start.stress, eps_n, x, r.state.stress, r.tangent);
    if (lin.merit <= opt.tolerance) {
      a.ok = true;
      a.result = std::move(r);
      a.d_eps = x;
      return a;
    }
    // Backtracking on the scaled residual: halve the last Newton step while it made things worse.
    if (lin.merit > merit_base && backtracks < 5) {
      alpha *= 0.5;
      ++backtracks;
      x = x_base + alpha * dx;
      continue;
    }
    x_base = x;
    merit_base = lin.merit;
    if (!newton_step(lin, dx))
      return fail("singular Jacobian of the stage conditions (no resistance along the path)", 0.5);
    alpha = 1.0;
    backtracks = 0;
    x = x_base + dx;
  }
  return fail(fmt::format("Newton did not converge in {} iterations (scaled residual {:.3g})",
                          opt.max_iterations, merit_base),
              0.5);
}

double lateral(const Vec6& s) {
  return 0.5 * (s[1] + s[2]);
}

} // namespace

bool ElementTestResult::completed() const {
  for (const auto& s : stages)
    if (s.status != StageStatus::Completed) return false;
  return true;
}

ElementTestResult run_element_test(const Material& material, const MaterialState& initial,
                                   const std::vector<Stage>& stages, const DriverOptions& opt,
                                   const Log* log) {
  std::vector<std::string> names;
  for (const auto& iv : material.internals())
    names.push_back(iv.name);
  return run_element_test(
      [&material](const MaterialState& s, const Vec6& d) { return material.step(s, d); }, initial,
      stages, opt, log, names);
}

ElementTestResult run_element_test(const StepFunction& material, const MaterialState& initial,
                                   const std::vector<Stage>& stages, const DriverOptions& opt,
                                   const Log* log, const std::vector<std::string>& internal_names) {
  if (internal_names.size() > std::size_t(kMaxInternal))
    throw std::invalid_argument("run_element_test: more internal variables than kMaxInternal");
  ElementTestResult res;
  res.internal_names = internal_names;
  MaterialState state = initial;
  Vec6 eps = Vec6::Zero();
  double u = 0;

  ElementStep row0;
  row0.sigma = state.stress;
  row0.internal = state.internal;
  row0.v = state.v;
  res.steps.push_back(row0);

  // The tangent used by the first predictor: a zero increment from the initial state.
  Mat6 D_predict = Mat6::Identity() * std::max(1.0, state.stress.cwiseAbs().maxCoeff()) * 1e3;
  {
    const StepResult r0 = material(state, Vec6::Zero());
    ++res.evaluations;
    if (r0.status == StepStatus::Ok) D_predict = r0.tangent;
  }

  std::unique_ptr<Progress> progress;
  if (log) progress = std::make_unique<Progress>(*log, "element test", double(stages.size()));

  for (std::size_t k = 0; k < stages.size(); ++k) {
    const Stage& stage = stages[k];
    StageReport rep;
    rep.name = stage.name;
    rep.goal = stage.goal;
    rep.first_step = int(res.steps.size());

    std::array<double, 6> g0{}, change{};
    for (int i = 0; i < 6; ++i) {
      const Condition& c = stage.conditions[i];
      g0[i] = eval(c, state.stress, eps);
      change[i] = c.absolute ? c.value - g0[i] : c.value;
    }
    bool stress_driven = false;
    for (int i = 0; i < 6; ++i)
      if (change[i] != 0 && stage.conditions[i].on_stress()) stress_driven = true;
    // Undrained: the total lateral stress is the cell pressure, so du = -d s_lateral.
    const double u_start = stage.undrained ? u : 0.0;
    const double lateral_start = lateral(state.stress);

    const double df_nominal = 1.0 / stage.increments;
    const double df_min = std::ldexp(df_nominal, -opt.max_cuts);
    double f = 0, df = df_nominal;
    int cuts = 0;
    while (f < 1.0) {
      double df_try = std::min(df, 1.0 - f);
      if (1.0 - (f + df_try) < 1e-12) df_try = 1.0 - f;
      std::array<double, 6> goal{};
      for (int i = 0; i < 6; ++i)
        goal[i] = g0[i] + (f + df_try) * change[i];
      Attempt a = solve_increment(material, state, eps, stage.conditions, goal, D_predict, opt,
                                  res.evaluations);
      if (!a.ok) {
        ++cuts;
        df = df_try * a.cut_factor;
        if (df < df_min) {
          const Vec6& s = state.stress;
          const double p = p_of(s), q = q_of(s);
          rep.status = stress_driven ? StageStatus::Stalled : StageStatus::Failed;
          rep.message = fmt::format(
              "stage {} ({}, {}) stopped at {:.4g} % of the stage: the increment could not be "
              "solved at 2^-{} of its nominal size ({}); p = {:.6g} Pa, q = {:.6g} Pa, eta = "
              "{:.6g}",
              k + 1, stage.name, stage.goal, 100 * f, opt.max_cuts, a.reason, p, q, q / p);
          if (stress_driven)
            rep.message += ". Under stress control this is the material's limit (near the "
                           "critical state the material offers no resistance to shear): drive "
                           "the stage with a strain target (e.g. until: eps_a) to approach it";
          break;
        }
        continue;
      }
      state = a.result.state;
      eps += a.d_eps;
      f += df_try;
      D_predict = a.result.tangent;
      u = stage.undrained ? u_start - (lateral(state.stress) - lateral_start) : 0.0;

      ElementStep row;
      row.stage = int(k);
      row.sigma = state.stress;
      row.eps = eps;
      row.internal = state.internal;
      row.v = state.v;
      row.u = u;
      row.plastic = a.result.plastic;
      row.iterations = a.iterations;
      row.material_iterations = a.result.iterations;
      row.substeps = a.result.substeps;
      row.cuts = cuts;
      res.steps.push_back(row);
      cuts = 0;
      if (df < df_nominal) df = std::min(df_nominal, 2 * df);
      if (progress) progress->update(double(k) + f);
    }
    rep.n_steps = int(res.steps.size()) - rep.first_step;
    const bool stop = rep.status != StageStatus::Completed;
    res.stages.push_back(std::move(rep));
    if (stop) break;
  }
  if (progress) progress->finish();
  res.final_state = state;
  return res;
}

} // namespace clastic::constitutive
