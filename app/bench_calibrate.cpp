// `clastic bench calibrate`: what a calibration costs and what its accuracy costs in time
// (docs/calibration.md). Synthetic truth (MCC: M 1.25, lambda 0.2, kappa 0.02, nu 0.25) along the
// seed paper's protocol, isotropic 5 -> 40 MPa, unloading to 20 MPa and the probes a..h (10
// paths, 30-40 rows each, 1 % multiplicative noise, seed 1), generated with 2,000 driver
// increments per path:
//   1. one objective evaluation over all paths, against the forward model's increments;
//   2. the parameter error against the number of forward runs (one start, BOBYQA capped);
//   3. the whole calibration with intervals and profiles (20 starts, CRS2) on 1 and 2 threads.
#ifdef CLASTIC_HAVE_CALIBRATION
#include "commands.hpp"

#include "clastic/calibration/fit.hpp"
#include "clastic/calibration/synthetic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace clastic::app {

namespace {

using namespace calibration;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<Path> paper_paths(double noise) {
  const auto mat = constitutive::build_material(constitutive::material_values(
      "mcc", {{"M", 1.25}, {"lambda", 0.2}, {"kappa", 0.02}, {"nu", 0.25}}));
  ForwardOptions fine;
  fine.increments = 2000;
  using synthetic::observed;
  using synthetic::template_path;
  std::vector<Path> paths;
  paths.push_back(observed(
      *mat, template_path("load", Control::Isotropic, 1, 0, 5e6, 0.9, 5e6, 0, 40, 40e6), fine));
  paths.push_back(observed(*mat,
                           template_path("unload", Control::Isotropic, -1, 0, 40e6,
                                         paths[0].rows.e.back(), 40e6, 0, 20, 20e6),
                           fine));
  const double e_un = paths[1].rows.e.back();
  for (const auto& pr : synthetic::paper_probes())
    paths.push_back(observed(
        *mat, template_path(pr.name, pr.control, pr.dp, pr.dq, 20e6, e_un, 40e6, 0, 30, pr.extent),
        fine));
  std::mt19937 rng(1);
  for (auto& p : paths)
    synthetic::add_noise(p, noise, rng);
  return paths;
}

CalibrationSetup paper_setup(int increments) {
  CalibrationSetup s;
  s.model = "mcc";
  s.fixed = {{"M", 1.0}, {"lambda", 0.3}, {"kappa", 0.045}, {"nu", 0.25}};
  s.free = {{"lambda", 0.05, 0.6, true, ""},
            {"kappa", 0.01, 0.5, true, "lambda"},
            {"M", 0.6, 2.0, true, ""}};
  s.paths = paper_paths(0.01);
  s.forward.increments = increments;
  return s;
}

double worst_error(const FitResult& r) {
  const double truth[] = {0.2, 0.02, 1.25};
  double w = 0;
  for (std::size_t i = 0; i < 3; ++i)
    w = std::max(w, std::abs(r.estimate[i] - truth[i]) / truth[i]);
  return w;
}

} // namespace

void add_bench_calibrate(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "calibrate", "Cost of the calibration: one objective evaluation, the error against the "
                   "forward runs, the whole fit with intervals (docs/calibration.md)");
  static int threads = 2;
  cmd->add_option("-t,--threads", threads, "threads of the whole fit (default 2)")
      ->check(CLI::Range(1, 64));
  cmd->callback([] {
    fmt::print("# clastic bench calibrate\n\nsynthetic MCC truth (M 1.25, lambda 0.2, kappa 0.02), "
               "the paper's protocol: 10 paths (isotropic load, unload, probes a..h), 1 %% noise; "
               "free lambda, kappa/lambda, M\n\n");
    fmt::print(
        "## 1. One objective evaluation over the 10 paths\n\n| increments per path | ms per "
        "evaluation (best of 20) | worst parameter error of the fit (1 start) |\n|---|---|---|\n");
    for (int inc : {50, 100, 200, 400, 800}) {
      CalibrationSetup s = paper_setup(inc);
      const std::vector<double> x = {0.2, 0.1, 1.25};
      double best = 1e300;
      for (int i = 0; i < 20; ++i) {
        const auto t0 = Clock::now();
        (void)objective(s, x);
        best = std::min(best, seconds_since(t0));
      }
      s.optimiser.starts = 1;
      s.optimiser.global_check = false;
      s.optimiser.profiles = false;
      const FitResult r = calibrate(s);
      fmt::print("| {} | {:.2f} | {:.3e} |\n", inc, 1e3 * best, worst_error(r));
      std::fflush(stdout);
    }
    fmt::print(
        "\n## 2. Parameter error against forward runs (200 increments, one start)\n\n| "
        "max evaluations | evaluations | objective | worst parameter error |\n|---|---|---|---|\n");
    for (int cap : {10, 20, 40, 80, 160, 320, 1000}) {
      CalibrationSetup s = paper_setup(200);
      s.optimiser.starts = 1;
      s.optimiser.global_check = false;
      s.optimiser.profiles = false;
      s.optimiser.max_evaluations = cap;
      const FitResult r = calibrate(s);
      fmt::print("| {} | {} | {:.6g} | {:.3e} |\n", cap, r.evaluations, r.objective,
                 worst_error(r));
      std::fflush(stdout);
    }
    fmt::print(
        "\n## 3. The whole calibration with intervals and profiles (200 increments, 20 starts, "
        "CRS2)\n\n| threads | wall s | evaluations | starts at the optimum | worst error | "
        "M 95 %% interval |\n|---|---|---|---|---|---|\n");
    for (int t : {1, threads}) {
      CalibrationSetup s = paper_setup(200);
      s.optimiser.threads = t;
      const auto t0 = Clock::now();
      const FitResult r = calibrate(s);
      const double secs = seconds_since(t0);
      fmt::print("| {} | {:.1f} | {} | {} of {} | {:.3e} | [{:.4f}, {:.4f}] |\n", t, secs,
                 r.evaluations, r.starts_at_optimum, r.starts.size(), worst_error(r), r.lower[2],
                 r.upper[2]);
      std::fflush(stdout);
      if (t == threads) break;
    }
  });
}

} // namespace clastic::app
#endif
