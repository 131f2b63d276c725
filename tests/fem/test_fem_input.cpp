// Bad `clastic fem` files get messages naming file:line, key, value and what is allowed.
#include "fem_test_util.hpp"

#include "clastic/core/error.hpp"

#include <gtest/gtest.h>

using namespace clastic::fem::test;

namespace {

const std::string elastic = "material: {model: linear_elastic}\n";

void expect_has(const std::string& msg, const std::vector<std::string>& parts) {
  ASSERT_FALSE(msg.empty()) << "no InputError";
  for (const auto& p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << msg << "\n  lacks: " << p;
}

} // namespace

TEST(FemInput, FaceNotOnTheMesh) {
  expect_has(input_error("mesh: {dim: 2}\n" + elastic +
                         "boundary:\n  - {face: z1, kind: pressure, value: 1}\n"),
             {"test.yaml:4", "boundary[0].face", "'z1'", "no such face", "x0, x1, y0, y1"});
}

TEST(FemInput, PressureTakesNoComponent) {
  expect_has(input_error("mesh: {dim: 3}\n" + elastic +
                         "boundary:\n  - {face: x1, kind: pressure, component: y}\n"),
             {"boundary[0].component", "normal", "kind: traction"});
}

TEST(FemInput, DisplacementNeedsComponent) {
  expect_has(input_error("mesh: {dim: 3}\n" + elastic +
                         "boundary:\n  - {face: x1, kind: displacement, rate: 1}\n"),
             {"boundary[0].kind", "needs its component"});
}

TEST(FemInput, ZAxisIn2D) {
  expect_has(input_error("mesh: {dim: 2}\n" + elastic +
                         "boundary:\n  - {face: x1, kind: displacement, component: z}\n"),
             {"component", "no such axis in 2-D"});
}

TEST(FemInput, UnknownKeyAndOutOfRange) {
  expect_has(input_error("mesh: {dim: 3, degre: 2}\n" + elastic),
             {"test.yaml:1", "mesh.degre", "unknown key", "degree"});
  expect_has(input_error("mesh: {dim: 3, degree: 3}\n" + elastic),
             {"mesh.degree", "'3'", "out of range", "[1, 2]"});
  expect_has(
      input_error("mesh: {dim: 3}\n" + elastic + "loading: {load_step: 0.5, load_step_max: 0.1}\n"),
      {"loading.load_step", "larger than load_step_max"});
}

TEST(FemInput, MccNeedsAnInitialStress) {
  expect_has(input_error("mesh: {dim: 3}\nmaterial: {model: mcc}\n"),
             {"initial_stress", "mcc needs"});
  expect_has(input_error("mesh: {dim: 3}\nmaterial: {model: mcc, lambda: 0.01, kappa: 0.02}\n"
                         "initial_stress: {kind: isotropic}\n"),
             {"material.lambda", "must exceed kappa"});
  expect_has(input_error("mesh: {dim: 2, shape: footing}\nmaterial: {model: mcc}\n"
                         "initial_stress: {kind: geostatic, unit_weight: 1.0e4}\n"),
             {"initial_stress.surcharge", "p = 0"});
}

TEST(FemInput, ShapeParametersMustBeUsed) {
  expect_has(input_error("mesh: {dim: 2, shape: quarter_ring, lx: 2}\n" + elastic),
             {"mesh.lx", "not used by shape: quarter_ring"});
  expect_has(input_error("mesh: {dim: 2, inner_radius: 0.3}\n" + elastic),
             {"mesh.inner_radius", "not used by shape: box"});
  expect_has(input_error("mesh: {dim: 2, shape: quarter_ring, inner_radius: 0.3, "
                         "outer_radius: 0.2}\n" +
                         elastic),
             {"mesh.outer_radius", "must exceed inner_radius"});
}

TEST(FemInput, HistoryTable) {
  expect_has(input_error("mesh: {dim: 2}\n" + elastic +
                         "boundary:\n  - {face: x1, kind: pressure, table: [0, 0, 1]}\n"),
             {"boundary[0].table", "(load factor t, value) pairs"});
  expect_has(input_error("mesh: {dim: 2}\n" + elastic +
                         "boundary:\n  - {face: x1, kind: pressure, table: [0, 0, 0, 1]}\n"),
             {"boundary[0].table", "load factors must increase"});
  const auto cfg =
      config_from("mesh: {dim: 2}\n" + elastic +
                  "boundary:\n  - {face: x1, kind: pressure, table: [0, 0, 1, 10, 3, 0]}\n");
  ASSERT_EQ(cfg.boundary.size(), 1u);
  EXPECT_DOUBLE_EQ(cfg.boundary[0].at(0.5), 5.0);
  EXPECT_DOUBLE_EQ(cfg.boundary[0].at(2.0), 5.0);
  EXPECT_DOUBLE_EQ(cfg.boundary[0].at(4.0), 0.0);
}

TEST(FemInput, TwoConditionsOnOneComponentAreRejectedAtSetUp) {
  try {
    (void)run_yaml("mesh: {dim: 2}\n" + elastic +
                   "boundary:\n  - {face: x1, kind: displacement, component: x}\n"
                   "  - {face: x1, kind: traction, component: x, value: 1}\n");
    FAIL() << "no error";
  } catch (const clastic::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test.yaml:5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("second condition"), std::string::npos) << msg;
  }
}

// A load-factor end that the step cap cannot reach (1e300 used to run for ever) is refused
// before the run; a run that meets the cap stops as failed with the reason.
TEST(FemInput, LoadFactorEndBeyondTheStepCapIsRefused) {
  expect_has(
      input_error("mesh: {dim: 2}\n" + elastic + "loading: {load_factor_end: 1.0e300}\n"),
      {"test.yaml:3", "loading.load_factor_end", "exceed max_steps = 100000", "raise max_steps"});
  expect_has(input_error("mesh: {dim: 2}\n" + elastic +
                         "loading: {load_factor_end: 10, load_step_max: 0.1, max_steps: 50}\n"),
             {"loading.load_factor_end",
              "load_factor_end / load_step_max = 100 steps exceed max_steps = 50"});
}

TEST(FemInput, RunStopsAtTheStepCap) {
  const auto rep = run_yaml("mesh: {dim: 2, nx: 1, ny: 1}\n" + elastic +
                            "loading: {load_factor_end: 1, load_step: 0.1, load_step_max: 0.25, "
                            "growth: 1, max_steps: 4}\n"
                            "boundary:\n  - {face: x0, kind: displacement, component: x}\n"
                            "  - {face: y0, kind: displacement, component: y}\n"
                            "  - {face: x1, kind: displacement, component: x, rate: 0.01}\n");
  EXPECT_EQ(rep.status, clastic::fem::RunStatus::Failed);
  EXPECT_NE(rep.message.find("max_steps = 4"), std::string::npos) << rep.message;
  EXPECT_EQ(rep.steps.size(), 5u); // the initial state and 4 steps of 0.1 (growth 1)
}

// The loading keys were named as if the load factor were a time (t_end, dt, dt_min, dt_max;
// the glossary's dt is the DEM time step in s): an input with an old key is told the new one,
// at its line, never a plain "unknown key".
TEST(FemInput, OldLoadingKeysNameTheirNewNames) {
  const std::vector<std::pair<std::string, std::string>> renamed{{"t_end", "load_factor_end"},
                                                                 {"dt", "load_step"},
                                                                 {"dt_min", "load_step_min"},
                                                                 {"dt_max", "load_step_max"}};
  for (const auto& [from, to] : renamed)
    expect_has(
        input_error("mesh: {dim: 2}\n" + elastic + "loading:\n  growth: 1\n  " + from + ": 0.5\n"),
        {"test.yaml:5", "loading." + from, "this key was renamed to loading." + to});
}

// output.record (a flag) was named as the glossary's `record` (the path of a record): it is now
// write_record, and the old key names it.
TEST(FemInput, OutputRecordWasRenamedWriteRecord) {
  expect_has(input_error("mesh: {dim: 2}\n" + elastic + "output:\n  vtu: false\n  record: false\n"),
             {"test.yaml:5", "output.record", "this key was renamed to output.write_record"});
  EXPECT_FALSE(config_from("mesh: {dim: 2}\n" + elastic + "output:\n  write_record: false\n")
                   .output.write_record);
}
