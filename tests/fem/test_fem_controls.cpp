// Stress-path controls on the FE specimen (docs/fem.md, "Stress-path controls"): a lateral
// pressure of unknown magnitude, solved by the global Newton with the displacements (bordered
// system), holds p, q - k p or eps_v while the axial platen is displaced. The smooth-platen
// specimen is homogeneous, so every step must equal the element-test driver (which solves the
// same conditions at one material point by its own Newton) to the solvers' tolerances.
#include "fem_test_util.hpp"

#include "clastic/constitutive/element_test.hpp"
#include "clastic/constitutive/mcc.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/record.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace clastic;
using namespace clastic::fem;
using namespace clastic::fem::test;
using constitutive::Vec6;

namespace {

constexpr double p0 = 1e5, ocr = 1.5, e0 = 0.6;

constitutive::MccParameters mcc_params() {
  constitutive::MccParameters par;
  par.M = 1.25, par.lambda = 0.2, par.kappa = 0.02, par.nu = 0.25;
  return par;
}

double rel(const Vec6& a, const Vec6& b) {
  return (a - b).norm() / b.norm();
}

/// The 3-D specimen (axial x, as the driver), rollers on x0 y0 z0, x1 displaced by -ea over
/// the run, the lateral faces y1 z1 under the control `control` (a YAML flow map); `extra`
/// (whole lines) follows the control: further control items or top-level keys.
std::string specimen(int n, double ea, const std::string& control, const std::string& extra = "") {
  return fmt::format(
      "mesh: {{dim: 3, degree: 1, nx: 2, ny: 2, nz: 2}}\n"
      "material: {{model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}}\n"
      "initial_stress: {{kind: isotropic, p0: {}, ocr: {}, e0: {}}}\n"
      "loading: {{load_factor_end: 1, load_step: {}, load_step_max: {}, growth: 1}}\n"
      "solver: {{tolerance: 1.0e-12}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: z0, kind: displacement, component: z}}\n"
      "  - {{face: x1, kind: displacement, component: x, rate: {}}}\n"
      "controls:\n"
      "  - {}\n"
      "{}",
      p0, ocr, e0, 1.0 / n, 1.0 / n, -ea, control, extra);
}

constitutive::ElementTestResult driver(const constitutive::Stage& stage) {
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
  return constitutive::run_element_test(law, initial, {stage}, dopt);
}

/// Every step of the FE run equals the driver: stress, strain, pc and the control pressure
/// (= the lateral stress of the homogeneous specimen), 1e-8 relative: FE Newton 1e-12 on the
/// merit, driver 1e-12 on its conditions, the law's local tolerance entering both alike.
void expect_equal(const FemReport& rep, const constitutive::ElementTestResult& ref) {
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  ASSERT_TRUE(ref.completed());
  ASSERT_EQ(ref.steps.size(), rep.steps.size()) << "the driver cut its increments";
  bool yielded = false;
  for (std::size_t i = 1; i < ref.steps.size(); ++i) {
    const auto& s = rep.steps[i];
    const auto& r = ref.steps[i];
    EXPECT_LT(rel(s.stress, r.sigma), 1e-8) << "step " << i;
    EXPECT_LT(rel(s.strain, r.eps), 1e-8) << "step " << i;
    EXPECT_NEAR(s.internal[0], r.internal[0], 1e-8 * r.internal[0]) << "step " << i;
    ASSERT_EQ(s.control_pressure.size(), 1u);
    EXPECT_NEAR(s.control_pressure[0], r.sigma[1], 1e-8 * r.sigma.norm()) << "step " << i;
    EXPECT_LT(s.stress_spread, 1e-8 * p0) << "step " << i << ": not homogeneous";
    yielded = yielded || r.plastic;
  }
  EXPECT_TRUE(yielded) << "the path should reach the yield surface";
}

} // namespace

// Constant mean stress p = p0: the lateral pressure falls as the axial stress rises,
// sigma_r = (3 p0 - sigma_a) / 2.
TEST(FemControls, ConstantPEqualsElementTestDriver) {
  const int n = 20;
  const double ea = 0.05;
  const auto rep =
      run_yaml(specimen(n, ea, fmt::format("{{faces: [y1, z1], hold: p, pressure0: {}}}", p0)));
  expect_equal(rep, driver(constitutive::constant_p_stage(constitutive::Target::EpsA, ea, n)));
  for (const auto& s : rep.steps)
    EXPECT_NEAR(constitutive::mean_stress(s.stress), p0, 1e-9 * p0);
}

// A straight drained path dq/dp = 1.5 (between constant p, k = 0, and constant cell pressure,
// k = 3).
TEST(FemControls, StraightPathEqualsElementTestDriver) {
  const int n = 20;
  const double ea = 0.05, k = 1.5;
  const auto rep = run_yaml(specimen(
      n, ea, fmt::format("{{faces: [y1, z1], hold: path, slope: {}, pressure0: {}}}", k, p0)));
  expect_equal(rep, driver(constitutive::stress_path_stage(k, constitutive::Target::EpsA, ea, n)));
  for (const auto& s : rep.steps) {
    const double dp = constitutive::mean_stress(s.stress) - p0;
    EXPECT_NEAR(constitutive::deviator_q(s.stress), k * dp, 1e-9 * p0);
  }
}

// Undrained (isochoric): eps_v held at zero by the lateral pressure, instead of prescribing the
// lateral displacements as in FemMcc.UndrainedSpecimenEqualsMaterialPointSequence.
TEST(FemControls, UndrainedEqualsElementTestDriver) {
  const int n = 20;
  const double ea = 0.05;
  const auto rep =
      run_yaml(specimen(n, ea, fmt::format("{{faces: [y1, z1], hold: eps_v, pressure0: {}}}", p0)));
  expect_equal(rep,
               driver(constitutive::undrained_triaxial_stage(constitutive::Target::EpsA, ea, n)));
  for (const auto& s : rep.steps)
    EXPECT_NEAR(constitutive::volumetric_strain(s.strain), 0, 1e-12);
}

// The Newton of the bordered system keeps the consistent tangent's quadratic convergence:
// the observed order log r_k+1 / log r_k > 1.7 (2 exact) for 1e-13 < r_k < 1e-2, as in
// FemMcc.NewtonConvergesQuadratically.
TEST(FemControls, BorderedNewtonConvergesQuadratically) {
  const auto rep = run_yaml(specimen(
      10, 0.05, fmt::format("{{faces: [y1, z1], hold: path, slope: 1.5, pressure0: {}}}", p0)));
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  int pairs = 0;
  for (std::size_t i = 1; i < rep.steps.size(); ++i) {
    const auto& r = rep.steps[i].residuals;
    std::string seq;
    for (double x : r)
      seq += fmt::format(" {:.2e}", x);
    for (std::size_t k = 0; k + 1 < r.size(); ++k) {
      if (r[k] > 1e-2 || r[k + 1] < 1e-13) continue;
      ++pairs;
      EXPECT_GT(std::log(r[k + 1]) / std::log(r[k]), 1.7) << "step " << i << ":" << seq;
    }
  }
  EXPECT_GE(pairs, 3);
}

// Bad control items get file:line messages naming the key, value and what is allowed.
TEST(FemControls, BadInputMessages) {
  const auto base = specimen(2, 0.01, "{}");
  const auto with = [&](const std::string& c) {
    auto y = base;
    y.replace(y.rfind("{}"), 2, c);
    return input_error(y);
  };
  auto m = with("{faces: [y1, q9], hold: p, pressure0: 1.0e5}");
  EXPECT_NE(m.find("q9"), std::string::npos) << m;
  EXPECT_NE(m.find("one of"), std::string::npos) << m;
  m = with("{faces: y1, hold: p, pressure0: 1.0e5}");
  EXPECT_NE(m.find("not a list of faces"), std::string::npos) << m;
  m = with("{faces: [y1], hold: path, pressure0: 1.0e5}");
  EXPECT_NE(m.find("slope"), std::string::npos) << m;
  m = with("{faces: [y1], hold: p, slope: 1, pressure0: 1.0e5}");
  EXPECT_NE(m.find("used only by hold: path"), std::string::npos) << m;
  m = with("{faces: [y1], hold: volume, pressure0: 1.0e5}");
  EXPECT_NE(m.find("volume"), std::string::npos) << m;
  m = with("{faces: [y1], hold: p}");
  EXPECT_NE(m.find("pressure0"), std::string::npos) << m;
  EXPECT_NE(m.find("test.yaml:"), std::string::npos) << m;
}

// A control on a face whose normal displacement is prescribed (here the roller x0) can do no
// work, so its pressure is undetermined: an input error naming the control, not a failed solve.
TEST(FemControls, PressureThatDoesNoWorkIsAnInputError) {
  const auto yaml = specimen(2, 0.01, fmt::format("{{faces: [x0], hold: p, pressure0: {}}}", p0));
  try {
    (void)run_yaml(yaml);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("does no work"), std::string::npos) << m;
    EXPECT_NE(m.find("test.yaml:"), std::string::npos) << m;
  }
}

// The record carries each control's pressure (series/control_pressure, rows = steps, one column
// per control; one control is a 1-D series). Read back from the file, on the smooth specimen it is
// the driver's lateral stress sigma_3 at every step and for every kind of hold (1e-8 relative, as
// expect_equal: the file keeps the doubles unchanged, the difference is the two Newtons'
// tolerances), and it equals the recorded lateral stress of the specimen itself (series/sigma yy
// and zz).
TEST(FemControls, RecordHoldsControlPressureOfEachHold) {
  using constitutive::Target;
  const int n = 20;
  const double ea = 0.05, k = 1.5;
  struct Case {
    std::string name, control, columns;
    constitutive::Stage stage;
  };
  const std::vector<Case> cases{
      {"p", fmt::format("{{faces: [y1, z1], hold: p, pressure0: {}}}", p0), "hold p on y1 z1",
       constitutive::constant_p_stage(Target::EpsA, ea, n)},
      {"path", fmt::format("{{faces: [y1, z1], hold: path, slope: {}, pressure0: {}}}", k, p0),
       "hold path (slope 1.5) on y1 z1", constitutive::stress_path_stage(k, Target::EpsA, ea, n)},
      {"eps_v", fmt::format("{{faces: [y1, z1], hold: eps_v, pressure0: {}}}", p0),
       "hold eps_v on y1 z1", constitutive::undrained_triaxial_stage(Target::EpsA, ea, n)},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE("hold " + c.name);
    const ScratchDir dir("control_record_" + c.name);
    const auto rep = run_yaml(specimen(n, ea, c.control, dir.output()), MPI_COMM_WORLD, true);
    ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
    const auto ref = driver(c.stage);
    ASSERT_TRUE(ref.completed());
    const RecordReader r(dir.record());
    ASSERT_TRUE(r.has("series/control_pressure"));
    // One control: one column, stored as a 1-D series (the record's layout for n x 1).
    ASSERT_EQ(r.shape("series/control_pressure"), (std::vector<std::size_t>{n + 1u}));
    EXPECT_EQ(r.attribute("series/control_pressure", "columns"), c.columns);
    EXPECT_EQ(r.attribute("series/control_pressure", "unit"), "Pa");
    const auto cp = r.reals("series/control_pressure");
    const auto sigma = r.reals("series/sigma");
    const auto p = r.reals("series/p");
    ASSERT_EQ(ref.steps.size(), cp.size());
    EXPECT_DOUBLE_EQ(cp[0], p0) << "step 0 is the initial state: pressure0";
    for (std::size_t i = 0; i < cp.size(); ++i) {
      const double scale = ref.steps[i].sigma.norm();
      EXPECT_NEAR(cp[i], ref.steps[i].sigma[1], 1e-8 * scale) << "step " << i;
      EXPECT_NEAR(cp[i], sigma[6 * i + 1], 1e-8 * scale) << "step " << i;
      EXPECT_NEAR(cp[i], sigma[6 * i + 2], 1e-8 * scale) << "step " << i;
      if (c.name == "p") {
        EXPECT_NEAR(p[i], p0, 1e-9 * p0) << "step " << i;
      }
    }
    // The path must move the lateral stress, or the comparison above proves little.
    EXPECT_GT(std::abs(cp.back() - p0), 0.05 * p0);
  }
}

// Two controls, one column each: y1 holds p = p0 and z1 holds q about z, s_z - (s_x + s_y) / 2,
// at its initial 0, while x is compressed. Together they give, in closed form,
// s_z = p0 and s_y = 2 p0 - s_x (constant p with b = (s_2 - s_3) / (s_1 - s_3) = 1/2), so the
// z1 column stays at p0 and the y1 column falls as the axial stress rises. 1e-9 p0: the
// conditions are met to the Newton tolerance 1e-12 on the merit (as the tests above).
TEST(FemControls, RecordHasOneColumnPerControl) {
  const int n = 10;
  const ScratchDir dir("control_record_two");
  const auto rep =
      run_yaml(specimen(n, 0.05, fmt::format("{{faces: [y1], hold: p, pressure0: {}}}", p0),
                        fmt::format("  - {{faces: [z1], hold: q, axial: z, pressure0: {}}}\n", p0) +
                            dir.output()),
               MPI_COMM_WORLD, true);
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const RecordReader r(dir.record());
  ASSERT_EQ(r.shape("series/control_pressure"), (std::vector<std::size_t>{n + 1u, 2u}));
  EXPECT_EQ(r.attribute("series/control_pressure", "columns"),
            "hold p on y1; hold q (axial z) on z1");
  const auto cp = r.reals("series/control_pressure");
  const auto sigma = r.reals("series/sigma");
  for (std::size_t i = 0; i <= static_cast<std::size_t>(n); ++i) {
    const double sx = sigma[6 * i];
    EXPECT_NEAR(cp[2 * i], 2 * p0 - sx, 1e-9 * p0) << "step " << i;
    EXPECT_NEAR(cp[2 * i + 1], p0, 1e-9 * p0) << "step " << i;
    EXPECT_NEAR(cp[2 * i], sigma[6 * i + 1], 1e-9 * p0) << "step " << i;
    EXPECT_NEAR(cp[2 * i + 1], sigma[6 * i + 2], 1e-9 * p0) << "step " << i;
  }
  EXPECT_GT(sigma[6 * n] - p0, 0.1 * p0) << "the axial stress must rise";
}
