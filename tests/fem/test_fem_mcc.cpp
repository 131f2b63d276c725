// Modified Cam Clay in the FE solver: the homogeneous specimen against the material point
// (direct mcc_step sequence and the element-test driver), Newton's quadratic convergence, and
// a softening case that cannot be carried to the end.
#include "fem_test_util.hpp"

#include "clastic/constitutive/element_test.hpp"
#include "clastic/constitutive/mcc.hpp"
#include "clastic/core/record.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace clastic;
using namespace clastic::fem;
using namespace clastic::fem::test;
using constitutive::Vec6;

namespace {

constexpr double p0 = 1e5, ocr = 1.5, e0 = 0.6;
const char* material = "material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}\n";

constitutive::MccParameters mcc_params() {
  constitutive::MccParameters par;
  par.M = 1.25, par.lambda = 0.2, par.kappa = 0.02, par.nu = 0.25;
  return par;
}

double rel(const Vec6& a, const Vec6& b) {
  return (a - b).norm() / b.norm();
}

} // namespace

// Undrained triaxial compression with every boundary displacement prescribed (smooth platens,
// constant volume: e_a along z, e_r = -e_a / 2): the FE specimen is homogeneous, so each of its
// quadrature points must follow exactly the material point driven by the same strain
// increments. 1e-8 relative: the Newton tolerance is 1e-10 and the law's own 1e-8 local
// tolerance enters both sides identically.
TEST(FemMcc, UndrainedSpecimenEqualsMaterialPointSequence) {
  const int n = 20;
  const double ea = 0.1; // total axial strain
  const std::string yaml =
      fmt::format("mesh: {{dim: 3, degree: 2, nx: 2, ny: 2, nz: 2}}\n{}"
                  "initial_stress: {{kind: isotropic, p0: {}, ocr: {}, e0: {}}}\n"
                  "loading: {{load_factor_end: 1, load_step: {}, load_step_max: {}, growth: 1}}\n"
                  "boundary:\n"
                  "  - {{face: x0, kind: displacement, component: x}}\n"
                  "  - {{face: y0, kind: displacement, component: y}}\n"
                  "  - {{face: z0, kind: displacement, component: z}}\n"
                  "  - {{face: x1, kind: displacement, component: x, rate: {}}}\n"
                  "  - {{face: y1, kind: displacement, component: y, rate: {}}}\n"
                  "  - {{face: z1, kind: displacement, component: z, rate: {}}}\n",
                  material, p0, ocr, e0, 1.0 / n, 1.0 / n, ea / 2, ea / 2, -ea);
  const auto rep = run_yaml(yaml);
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  ASSERT_EQ(rep.steps.size(), static_cast<std::size_t>(n + 1));

  const auto par = mcc_params();
  const constitutive::StepOptions opt;
  Vec6 s0 = Vec6::Zero();
  s0.head<3>().setConstant(p0);
  auto state = constitutive::mcc_state_from_stress(par, s0, ocr * p0, 1 + e0);
  Vec6 d_eps = Vec6::Zero();
  d_eps << -ea / 2 / n, -ea / 2 / n, ea / n, 0, 0, 0;
  bool yielded = false;
  for (int i = 1; i <= n; ++i) {
    const auto r = constitutive::mcc_step(par, opt, state, d_eps);
    ASSERT_EQ(r.status, constitutive::StepStatus::Ok) << r.reason;
    state = r.state;
    yielded = yielded || r.plastic;
    const auto& s = rep.steps[static_cast<std::size_t>(i)];
    EXPECT_LT(rel(s.stress, state.stress), 1e-8) << "step " << i;
    EXPECT_NEAR(s.internal[0], constitutive::pc_of(state), 1e-8 * constitutive::pc_of(state))
        << "step " << i;
    EXPECT_LT(s.stress_spread, 1e-8 * p0) << "step " << i << ": not homogeneous";
    EXPECT_EQ(s.cutbacks, 0);
  }
  EXPECT_TRUE(yielded) << "the path should reach the yield surface";
}

namespace {

std::string drained_yaml(int n, double ea, int nx, int degree, double ocr_) {
  // Axial direction x, as in the element-test driver; cell pressure p0 on y1 and z1.
  return fmt::format(
      "mesh: {{dim: 3, degree: {}, nx: {}, ny: {}, nz: {}}}\n{}"
      "initial_stress: {{kind: isotropic, p0: {}, ocr: {}, e0: {}}}\n"
      "loading: {{load_factor_end: 1, load_step: {}, load_step_max: {}, growth: 1}}\n"
      "solver: {{tolerance: 1.0e-12}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: z0, kind: displacement, component: z}}\n"
      "  - {{face: x1, kind: displacement, component: x, rate: {}}}\n"
      "  - {{face: y1, kind: pressure, value: {}}}\n"
      "  - {{face: z1, kind: pressure, value: {}}}\n",
      degree, nx, nx, nx, material, p0, ocr_, e0, 1.0 / n, 1.0 / n, -ea, p0, p0);
}

} // namespace

// Drained triaxial compression (constant cell pressure, smooth platens) against the element-test
// driver, which solves the same mixed stress/strain conditions at one material point. Equal
// axial strain increments on both sides; 1e-8 relative (FE Newton 1e-12, driver 1e-9 on its
// conditions, relative to p0).
TEST(FemMcc, DrainedSpecimenEqualsElementTestDriver) {
  const int n = 20;
  const double ea = 0.05;
  const auto rep = run_yaml(drained_yaml(n, ea, 2, 1, ocr));
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  ASSERT_EQ(rep.steps.size(), static_cast<std::size_t>(n + 1));

  const auto par = mcc_params();
  const constitutive::StepOptions opt;
  Vec6 s0 = Vec6::Zero();
  s0.head<3>().setConstant(p0);
  const auto initial = constitutive::mcc_state_from_stress(par, s0, ocr * p0, 1 + e0);
  const constitutive::StepFunction law = [&](const constitutive::MaterialState& s, const Vec6& de) {
    return constitutive::mcc_step(par, opt, s, de);
  };
  constitutive::DriverOptions dopt;
  dopt.tolerance = 1e-12;
  const auto ref = constitutive::run_element_test(
      law, initial, {constitutive::drained_triaxial_stage(constitutive::Target::EpsA, ea, n)},
      dopt);
  ASSERT_TRUE(ref.completed());
  ASSERT_EQ(ref.steps.size(), rep.steps.size()) << "the driver cut its increments";
  for (std::size_t i = 1; i < ref.steps.size(); ++i) {
    EXPECT_LT(rel(rep.steps[i].stress, ref.steps[i].sigma), 1e-8) << "step " << i;
    EXPECT_LT(rel(rep.steps[i].strain, ref.steps[i].eps), 1e-8) << "step " << i;
    EXPECT_NEAR(rep.steps[i].internal[0], ref.steps[i].internal[0],
                1e-8 * ref.steps[i].internal[0]);
  }
  EXPECT_GT(rep.steps.back().yielded_fraction, 0.99);
}

// Newton with the consistent tangent converges quadratically near the solution: from one
// iteration to the next the relative residual r goes to about C r^2. Checked on every pair
// of iterations of a plastic drained run whose residual is between 1e-2 (near the solution)
// and 1e-13 (above round-off): the observed order log(r_k+1) / log(r_k) exceeds 1.7 (2 for
// exact quadratic convergence, ~1 for a non-consistent tangent).
TEST(FemMcc, NewtonConvergesQuadratically) {
  const auto rep = run_yaml(drained_yaml(10, 0.05, 2, 2, 1.0));
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  int pairs = 0;
  for (std::size_t i = 1; i < rep.steps.size(); ++i) {
    const auto& r = rep.steps[i].residuals;
    std::string seq;
    for (double x : r)
      seq += fmt::format(" {:.2e}", x);
    std::printf("step %zu residuals%s\n", i, seq.c_str());
    for (std::size_t k = 0; k + 1 < r.size(); ++k) {
      if (r[k] > 1e-2 || r[k + 1] < 1e-13) continue;
      ++pairs;
      EXPECT_GT(std::log(r[k + 1]) / std::log(r[k]), 1.7)
          << "step " << i << " iteration " << k << ":" << seq;
    }
  }
  EXPECT_GE(pairs, 3) << "too few iterations near the solution to judge the order";
}

// Heavily overconsolidated clay (dry side) under a rising axial *stress*: past the peak the
// soil softens and no equilibrium exists, so the run must stop with status Failed and a
// message after cutting the step below load_step_min, all recorded states finite and below the
// peak.
namespace {

std::string softening_specimen() {
  return fmt::format(
      "mesh: {{dim: 3, degree: 1, nx: 2, ny: 2, nz: 2}}\n{}"
      "initial_stress: {{kind: isotropic, p0: {}, ocr: 10, e0: {}}}\n"
      "loading: {{load_factor_end: 1, load_step: 0.1, load_step_max: 0.1, load_step_min: 1.0e-3}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: z0, kind: displacement, component: z}}\n"
      "  - {{face: x1, kind: pressure, value: {}, rate: 8.0e5}}\n"
      "  - {{face: y1, kind: pressure, value: {}}}\n"
      "  - {{face: z1, kind: pressure, value: {}}}\n",
      material, p0, e0, p0, p0, p0);
}

} // namespace

TEST(FemMcc, SofteningUnderStressControlEndsWithClearStatus) {
  const auto rep = run_yaml(softening_specimen());
  EXPECT_EQ(rep.status, RunStatus::Failed);
  EXPECT_NE(rep.message.find("load_step_min"), std::string::npos) << rep.message;
  // Peak of the drained path dq/dp = 3 on the ellipse pc = 10 p0 (M = 1.25): q = 5.65e5 Pa
  // (dry side, p = 2.9e5 < pc / 2): the run must stop before the axial stress exceeds it.
  const double q_peak = 5.66e5;
  for (const auto& s : rep.steps) {
    for (int k = 0; k < 6; ++k)
      ASSERT_TRUE(std::isfinite(s.stress[k]));
    EXPECT_LT(constitutive::deviator_q(s.stress), q_peak);
  }
  EXPECT_GT(rep.steps.size(), 3u);
  EXPECT_GT(rep.steps.back().load_factor, 0.5) << "it should get close to the peak before stopping";
}

// The run that cannot go on leaves its last converged state behind for inspection: the record
// (status failed, the message, every converged step) and the VTU of that state with its PVD.
TEST(FemMcc, FailedRunSavesLastConvergedState) {
  const ScratchDir dir("failed_state");
  auto yaml = softening_specimen() + dir.output();
  yaml.replace(yaml.find("vtu: false"), 10, "vtu: true");
  const auto rep = run_yaml(yaml, MPI_COMM_WORLD, true);
  ASSERT_EQ(rep.status, RunStatus::Failed);
  const RecordReader r(dir.record());
  EXPECT_EQ(r.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
  EXPECT_EQ(r.integers("series/iterations").size(), rep.steps.size());
  EXPECT_GT(r.integer_attribute("/", "dofs"), 0);
  EXPECT_EQ(r.attribute("/", "status"), "failed");
  EXPECT_EQ(r.attribute("/", "message"), rep.message);
  // The load factor is a pseudo-time: dimensionless, never series/time (a time in s).
  const auto t = r.reals("series/load_factor");
  ASSERT_EQ(t.size(), rep.steps.size());
  EXPECT_DOUBLE_EQ(t.back(), rep.steps.back().load_factor);
  EXPECT_EQ(r.attribute("series/load_factor", "unit"), "-");
  EXPECT_FALSE(r.has("series/time"));
  const auto q = r.reals("series/q");
  EXPECT_DOUBLE_EQ(q.back(), constitutive::deviator_q(rep.steps.back().stress));
  const auto base = std::filesystem::path(dir.record()).parent_path();
  EXPECT_TRUE(std::filesystem::exists(base / "run.pvd"));
  bool vtu = false;
  for (const auto& e : std::filesystem::directory_iterator(base))
    vtu = vtu || e.path().extension() == ".pvtu";
  EXPECT_TRUE(vtu) << "no PVTU of the last converged state in " << base;
}
