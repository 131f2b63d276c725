// `clastic bench constitutive`: what accuracy costs in time at the MCC material point
// (docs/accuracy-cost.md). For each integrator, increment count (1 ... 10,000) and, for the
// explicit one, tolerance STOL (1e-2 ... 1e-10), along two paths with closed forms:
//   undrained triaxial compression (OCR 1, strain control to eps_a = 1 %, where the stress path
//   bends most), error max(|dp'| / p', |dq| / q) at the end against UndrainedTriaxial;
//   drained triaxial compression at constant cell pressure (OCR 1, stress control to
//   eta = 1.0), error max(|d eps_v| / eps_v, |d eps_q| / eps_q) at the end against
//   DrainedStressPath.
// Printed: the error, the cost of one material-point update (ns, the accepted increments
// replayed through mcc_step alone) and of the whole path through the element-test driver (us,
// with its Newton iterations on the stage conditions).
// A second table puts the registered Cam Clay models side by side (built through the registry,
// called through Material::step as the driver and the FE solver call them): a drained triaxial
// compression at constant cell pressure to eps_a = 5 % in 10 ... 1,000 increments, its end
// error against the same model in 100,000 increments, and ns per update with its ratio to mcc,
// the models' updates timed in interleaved rounds (best of each).
#include "commands.hpp"

#include "clastic/constitutive/closed_form.hpp"
#include "clastic/constitutive/element_test.hpp"
#include "clastic/constitutive/element_test_io.hpp"
#include "clastic/constitutive/model.hpp"
#include "clastic/core/files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <vector>

namespace clastic::app {

namespace {

using namespace constitutive;
using Clock = std::chrono::steady_clock;

MccParameters bench_material() {
  MccParameters m;
  m.M = 1.25;
  m.lambda = 0.2;
  m.kappa = 0.02;
  m.elasticity = Elasticity::ConstantPoisson;
  m.nu = 0.25;
  return m;
}
constexpr double p0 = 1e7, e0 = 0.8;

struct Row {
  std::string path, integrator;
  int steps = 0;
  double stol = 0; // explicit only
  double error = std::numeric_limits<double>::quiet_NaN();
  long evaluations = 0; // step-function calls by the driver
  double substeps = 0;  // explicit: mean substeps per accepted update
  double ns_update = 0; // one mcc_step call, accepted increments replayed
  double us_path = 0;   // the whole path through the driver
  std::string note;
};

// Best of `reps` timings of f (seconds), reps chosen so the total is about `budget` seconds.
template <class F> double best_time(F&& f, double budget) {
  const auto t0 = Clock::now();
  f();
  const double first = std::chrono::duration<double>(Clock::now() - t0).count();
  const int reps = std::clamp(int(budget / std::max(first, 1e-9)), 0, 50);
  double best = first;
  for (int i = 0; i < reps; ++i) {
    const auto t = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t).count());
  }
  return best;
}

Row measure(bool undrained, Integrator integ, int steps, double stol, double budget) {
  const MccParameters m = bench_material();
  StepOptions opt;
  opt.integrator = integ;
  if (integ == Integrator::Explicit) opt.tolerance = stol;
  const StepFunction f = mcc_step_function(m, opt);
  const MaterialState s0 = mcc_isotropic_state(m, p0, 1.0, e0);
  closed_form::DrainedStressPath drained(m, p0, 0, p0, 1 + e0, 1, 3);
  const std::vector<Stage> stages = {
      undrained ? undrained_triaxial_stage(Target::EpsA, 0.01, steps)
                : drained_triaxial_stage(Target::Q, 3 * drained.t_at_eta(1.0), steps)};

  Row row;
  row.path = undrained ? "undrained" : "drained";
  row.integrator = integ == Integrator::Implicit ? "implicit" : "explicit";
  row.steps = steps;
  row.stol = integ == Integrator::Explicit ? stol : 0;

  ElementTestResult r = run_element_test(f, s0, stages, DriverOptions{});
  row.evaluations = r.evaluations;
  if (!r.completed()) {
    row.note = r.stages.empty() ? "no stage" : r.stages.back().message.substr(0, 80);
    return row;
  }
  const auto col = [&](const char* n) { return element_test_series(r, n).back(); };
  if (undrained) {
    const closed_form::UndrainedTriaxial ref(m, p0, p0, 1 + e0);
    const closed_form::PathPoint c = ref.at_eps_q(col("eps_q"));
    row.error = std::max(std::abs(col("p") - c.p) / c.p, std::abs(col("q") - c.q) / c.q);
  } else {
    const closed_form::PathPoint c = drained.at(drained.t_at_q(col("q")));
    row.error = std::max(std::abs(col("eps_v") - c.eps_v) / c.eps_v,
                         std::abs(col("eps_q") - c.eps_q) / c.eps_q);
  }
  long substeps = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i)
    substeps += r.steps[i].substeps;
  row.substeps = double(substeps) / double(r.steps.size() - 1);

  // Material cost alone: replay the accepted increments from their start states.
  std::vector<MaterialState> starts;
  std::vector<Vec6> incs;
  {
    MaterialState s = s0;
    for (std::size_t i = 1; i < r.steps.size(); ++i) {
      const Vec6 d = r.steps[i].eps - r.steps[i - 1].eps;
      starts.push_back(s);
      incs.push_back(d);
      const StepResult sr = mcc_step(m, opt, s, d);
      s = sr.state;
    }
  }
  volatile double sink = 0;
  const double t_mat = best_time(
      [&] {
        double acc = 0;
        for (std::size_t i = 0; i < incs.size(); ++i)
          acc += pc_of(mcc_step(m, opt, starts[i], incs[i]).state);
        sink = sink + acc;
      },
      budget);
  row.ns_update = 1e9 * t_mat / double(incs.size());
  const double t_path =
      best_time([&] { r = run_element_test(f, s0, stages, DriverOptions{}); }, budget);
  row.us_path = 1e6 * t_path;
  return row;
}

struct ModelCase {
  std::string label;
  std::map<std::string, double> reals;
  std::map<std::string, std::string> choices;
};

std::vector<ModelCase> model_cases() {
  const std::map<std::string, double> base = {{"M", 1.25}, {"nu", 0.25}};
  auto with = [&](std::map<std::string, double> extra) {
    std::map<std::string, double> m = base;
    m.insert(extra.begin(), extra.end());
    return m;
  };
  return {
      {"mcc", with({{"lambda", 0.2}, {"kappa", 0.02}}), {{"model", "mcc"}}},
      {"breakage_cam_clay (M_yield = M)",
       with({{"lambda", 0.2}, {"kappa", 0.02}}),
       {{"model", "breakage_cam_clay"}}},
      {"breakage_cam_clay (M_yield = 0.8 M)",
       with({{"lambda", 0.2}, {"kappa", 0.02}, {"M_yield", 1.0}}),
       {{"model", "breakage_cam_clay"}}},
      {"breakage_cam_clay (ln e - ln p)",
       with({{"lambda_e", 0.15}, {"kappa_e", 0.02}}),
       {{"model", "breakage_cam_clay"}, {"compression", "ln_e_ln_p"}}},
  };
}

struct ModelRun {
  ElementTestResult r;
  std::vector<MaterialState> starts;
  std::vector<Vec6> incs;
};

ModelRun model_run(const Material& mat, int steps) {
  ModelRun out;
  const MaterialState s0 = mat.isotropic_state(p0, p0, e0);
  out.r = run_element_test(mat, s0, {drained_triaxial_stage(Target::EpsA, 0.05, steps)},
                           DriverOptions{});
  MaterialState s = s0;
  for (std::size_t i = 1; i < out.r.steps.size(); ++i) {
    const Vec6 d = out.r.steps[i].eps - out.r.steps[i - 1].eps;
    out.starts.push_back(s);
    out.incs.push_back(d);
    s = mat.step(s, d).state;
  }
  return out;
}

void model_table(double budget) {
  fmt::print("\n## The registered Cam Clay models (drained triaxial, constant cell pressure, "
             "eps_a 0 -> 5 %, p0 = 10 MPa, OCR 1, e0 0.8)\n\n");
  fmt::print("| model | integrator | steps | error vs 100,000 steps | ns/update | vs mcc |\n"
             "|---|---|---|---|---|---|\n");
  const auto cases = model_cases();
  for (Integrator integ : {Integrator::Implicit, Integrator::Explicit}) {
    StepOptions opt;
    opt.integrator = integ;
    if (integ == Integrator::Explicit) opt.tolerance = 1e-6;
    std::vector<MaterialPtr> mats;
    std::vector<ElementStep> fine;
    for (const auto& c : cases) {
      mats.push_back(
          build_material(material_values(c.choices.at("model"), c.reals, c.choices), opt));
      fine.push_back(model_run(*mats.back(), 100000).r.steps.back());
    }
    for (int steps : {10, 100, 1000}) {
      std::vector<ModelRun> runs;
      for (const auto& m : mats)
        runs.push_back(model_run(*m, steps));
      // Interleaved rounds: every model's replay once per round, the best of each kept.
      std::vector<double> best(mats.size(), 1e300);
      const int rounds = 7;
      volatile double sink = 0;
      for (int round = 0; round < rounds; ++round)
        for (std::size_t k = 0; k < mats.size(); ++k) {
          const ModelRun& mr = runs[k];
          const double t = best_time(
              [&] {
                double acc = 0;
                for (std::size_t i = 0; i < mr.incs.size(); ++i)
                  acc += mats[k]->step(mr.starts[i], mr.incs[i]).state.stress[0];
                sink = sink + acc;
              },
              budget / rounds);
          best[k] = std::min(best[k], t / double(mr.incs.size()));
        }
      for (std::size_t k = 0; k < mats.size(); ++k) {
        const ElementStep& end = runs[k].r.steps.back();
        const double err = std::max(
            std::abs(deviator_q(end.sigma) - deviator_q(fine[k].sigma)) / deviator_q(fine[k].sigma),
            std::abs(volumetric_strain(end.eps) - volumetric_strain(fine[k].eps)) /
                std::abs(volumetric_strain(fine[k].eps)));
        fmt::print("| {} | {} | {} | {:.3e} | {:.0f} | {:.2f}x |{}\n", cases[k].label,
                   integ == Integrator::Implicit ? "implicit" : "explicit (STOL 1e-6)", steps, err,
                   1e9 * best[k], best[k] / best[0],
                   runs[k].r.completed() ? "" : " (stage stopped)");
        std::fflush(stdout);
      }
    }
  }
}

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

} // namespace

void add_bench_constitutive(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "constitutive",
      "Accuracy against cost of the MCC integrators along undrained and drained triaxial paths "
      "with closed forms (docs/accuracy-cost.md)");
  static std::string csv;
  static int max_steps = 10000;
  static double budget = 0.05;
  cmd->add_option("--csv", csv, "also write the table as CSV (clastic-plot accuracy)");
  cmd->add_option("--max-steps", max_steps, "largest increment count (default 10000)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--budget", budget, "seconds of repetitions per timing (default 0.05)")
      ->check(finite_in(0.0, 10.0));
  cmd->callback([] {
    fmt::print("# clastic bench constitutive\n\nmachine: {}; one thread\n", cpu_name());
    fmt::print("material: M 1.25, lambda 0.2, kappa 0.02, nu 0.25; p0 = 10 MPa, OCR 1, e0 0.8\n");
    fmt::print(
        "undrained: eps_a 0 -> 1 %, error max(|dp|/p, |dq|/q) at the end; drained: "
        "constant cell pressure to eta = 1.0, error max(|d eps_v|/eps_v, |d eps_q|/eps_q)\n\n");
    fmt::print("| path | integrator | steps | STOL | error | evaluations | substeps/update | "
               "ns/update | us/path | note |\n|---|---|---|---|---|---|---|---|---|---|\n");
    // The matrix: every increment count for the implicit return; for the explicit one a STOL
    // sweep at one increment count (1 undrained, where one increment is a straight strain path
    // and exact in the limit; 100 drained) and three STOLs across the increment counts.
    std::vector<Row> rows;
    std::vector<int> counts;
    for (int n = 1; n <= max_steps; n *= 10)
      counts.push_back(n);
    const auto emit = [&](Row r) {
      fmt::print("| {} | {} | {} | {} | {:.3e} | {} | {:.1f} | {:.0f} | {:.1f} | {} |\n", r.path,
                 r.integrator, r.steps, r.stol > 0 ? fmt::format("{:.0e}", r.stol) : "-", r.error,
                 r.evaluations, r.substeps, r.ns_update, r.us_path, r.note);
      std::fflush(stdout);
      rows.push_back(std::move(r));
    };
    for (bool undrained : {true, false}) {
      for (int n : counts)
        emit(measure(undrained, Integrator::Implicit, n, 0, budget));
      const int sweep_n = std::min(undrained ? 1 : 100, max_steps);
      for (int k = 2; k <= 10; ++k)
        emit(measure(undrained, Integrator::Explicit, sweep_n, std::pow(10.0, -k), budget));
      for (double stol : {1e-3, 1e-6, 1e-9})
        for (int n : counts)
          if (n != sweep_n) emit(measure(undrained, Integrator::Explicit, n, stol, budget));
    }
    if (!csv.empty()) {
      std::string s = "path,integrator,steps,stol,error,evaluations,substeps_per_update,"
                      "ns_per_update,us_per_path\n";
      for (const Row& r : rows)
        s += fmt::format("{},{},{},{:.3g},{:.6e},{},{:.3f},{:.3f},{:.3f}\n", r.path, r.integrator,
                         r.steps, r.stol, r.error, r.evaluations, r.substeps, r.ns_update,
                         r.us_path);
      write_text_atomic(csv, s);
      fmt::print("\ncsv: {}\n", csv);
    }
    model_table(budget);
  });
}

} // namespace clastic::app
