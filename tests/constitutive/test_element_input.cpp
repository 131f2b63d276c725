// Element-test input files: each kind of bad input gives its own message with file:line, key,
// value and what is allowed; the shipped examples and the embedded demo are valid.
#include "clastic/constitutive/element_test_io.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace clastic;
using namespace clastic::constitutive;

namespace {

// Line numbers below refer to this text (line 1: "material:").
const std::string good = "material:\n"           // 1
                         "  M: 1.25\n"           // 2
                         "  lambda: 0.2\n"       // 3
                         "  kappa: 0.02\n"       // 4
                         "initial:\n"            // 5
                         "  p0: 1.0e6\n"         // 6
                         "  e0: 0.8\n"           // 7
                         "stages:\n"             // 8
                         "  - type: isotropic\n" // 9
                         "    value: 2.0e6\n";   // 10

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

// The message of the InputError that reading `text` throws ("" if none).
std::string error_of(const std::string& text) {
  try {
    const auto in = InputFile::parse(text, "bad.yaml");
    (void)read_element_test(*in);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, const std::string& expected) {
  const std::string msg = error_of(text);
  EXPECT_NE(msg.find(expected), std::string::npos)
      << "expected: " << expected << "\n     got: " << msg;
}

} // namespace

TEST(ElementInput, GoodInputReads) {
  const auto in = InputFile::parse(good, "good.yaml");
  const ElementTestSetup s = read_element_test(*in);
  EXPECT_EQ(s.material->model(), "mcc");
  EXPECT_DOUBLE_EQ(s.values[0].real("M"), 1.25);
  EXPECT_DOUBLE_EQ(s.p0, 1e6);
  EXPECT_DOUBLE_EQ(s.pc0, 1e6); // ocr defaults to 1
  ASSERT_EQ(s.stages.size(), 1u);
  EXPECT_EQ(s.stages[0].kind, StageKind::Isotropic);
  EXPECT_EQ(s.stages[0].increments, 100);
}

TEST(ElementInput, UnknownKey) {
  expect_error(replace(good, "  lambda: 0.2", "  lamda: 0.2"),
               "bad.yaml:3: material.lamda: unknown key; allowed: one of: model, M, lambda");
}

TEST(ElementInput, UnknownSection) {
  expect_error(
      good + "materials:\n  M: 1\n",
      "bad.yaml:11: materials: unknown key; allowed: one of: material, integrator, driver, "
      "initial, stages");
}

TEST(ElementInput, WrongType) {
  expect_error(replace(good, "M: 1.25", "M: steep"),
               "bad.yaml:2: material.M = 'steep': not a number; allowed: (0, 3]");
  expect_error(replace(good, "    value: 2.0e6", "    value: 2.0e6\n    increments: 10.5"),
               "bad.yaml:11: stages[0].increments = '10.5': not an integer");
}

TEST(ElementInput, OutOfRange) {
  expect_error(replace(good, "M: 1.25", "M: 4"),
               "bad.yaml:2: material.M = '4': out of range; allowed: (0, 3]");
  expect_error(replace(good, "e0: 0.8", "e0: -0.1"),
               "bad.yaml:7: initial.e0 = '-0.1': out of range");
}

TEST(ElementInput, LambdaNotAboveKappa) {
  expect_error(replace(good, "lambda: 0.2", "lambda: 0.01"),
               "bad.yaml:3: material.lambda = '0.01': must exceed kappa; allowed: lambda > kappa");
}

TEST(ElementInput, MissingSection) {
  expect_error(replace(good, "initial:\n  p0: 1.0e6\n  e0: 0.8\n", ""),
               "initial: required section is missing");
  expect_error(replace(good, "material:\n  M: 1.25\n  lambda: 0.2\n  kappa: 0.02\n", ""),
               "material: required section is missing");
}

TEST(ElementInput, BadStageType) {
  expect_error(replace(good, "type: isotropic", "type: triax"),
               "bad.yaml:9: stages[0].type = 'triax': unknown stage type; allowed: one of: "
               "isotropic, oedometric, drained_triaxial, undrained_triaxial, constant_p, "
               "stress_path, mixed, simple_shear");
  expect_error(replace(good, "  - type: isotropic\n", "  - kind: isotropic\n"),
               "stages[0].type: required parameter is missing");
}

TEST(ElementInput, TargetNotAllowedForTheStage) {
  expect_error(replace(good, "    value: 2.0e6", "    until: eps_q\n    value: 0.1"),
               "bad.yaml:10: stages[0].until = 'eps_q': not a known choice; allowed: one of: p, "
               "eps_v");
  expect_error(
      replace(good, "    value: 2.0e6", "    value: -2.0e6"),
      "bad.yaml:10: stages[0].value = '-2000000': p must be a compressive (positive) stress");
  expect_error(replace(good, "    value: 2.0e6", "    increments: 10"),
               "stages[0].value: required parameter is missing");
}

// A stage's `steps` (the glossary's time steps of a DEM stage) is now `increments`, and the
// integrator's `method` (the glossary's optimisation method) `scheme`: the old keys name the new.
TEST(ElementInput, OldKeysNameTheirNewNames) {
  expect_error(replace(good, "    value: 2.0e6", "    value: 2.0e6\n    steps: 10"),
               "bad.yaml:11: stages[0].steps: this key was renamed to stages[0].increments");
  expect_error(good + "integrator:\n  method: explicit\n",
               "bad.yaml:12: integrator.method: this key was renamed to integrator.scheme");
  const auto in =
      InputFile::parse(replace(good, "    value: 2.0e6", "    value: 2.0e6\n    increments: 10") +
                           "integrator:\n  scheme: explicit\n",
                       "good.yaml");
  const ElementTestSetup s = read_element_test(*in);
  EXPECT_EQ(s.stages.at(0).increments, 10);
  EXPECT_EQ(s.integrator.integrator, Integrator::Explicit);
}

TEST(ElementInput, InitialStateRelations) {
  expect_error(replace(good, "  e0: 0.8", "  e0: 0.8\n  ocr: 2\n  pc0: 2.0e6"),
               "initial.pc0 = '2000000': ocr and pc0 are both given");
  expect_error(
      replace(good, "  e0: 0.8", "  e0: 0.8\n  pc0: 0.5e6"),
      "bad.yaml:8: initial.pc0 = '500000': the initial state lies outside the yield surface");
}

TEST(ElementInput, MixedStageLists) {
  const std::string mixed = replace(good, "  - type: isotropic\n    value: 2.0e6\n",
                                    "  - type: mixed\n"                       // 9
                                    "    control: [strain, strian, stress]\n" // 10
                                    "    change: [0.01, 0, 0]\n");            // 11
  expect_error(mixed, "bad.yaml:10: stages[0].control[1] = 'strian': unknown control; allowed: "
                      "strain or stress");
  expect_error(replace(replace(mixed, "strian", "stress"), "[0.01, 0, 0]", "[0.01, 0]"),
               "bad.yaml:11: stages[0].change = '<2 numbers>': wrong number of entries; allowed: "
               "exactly 3 numbers");
  EXPECT_EQ(error_of(replace(mixed, "strian", "stress")), "");
}

TEST(ElementInput, EmptyStagesAndSyntaxError) {
  expect_error(replace(good, "  - type: isotropic\n    value: 2.0e6\n", "  []\n"),
               "stages = '<empty list>': no stages");
  expect_error(replace(good, "  M: 1.25", "  M: [1.25"), "bad.yaml:");
}

TEST(ElementInput, DemoAndExamplesAreValid) {
  EXPECT_EQ(error_of(element_test_demo_input()), "");
  // tests/constitutive/data -> the repository root (lexically: data/ need not exist).
  const std::filesystem::path dir =
      std::filesystem::path(CLASTIC_TEST_DATA_DIR).parent_path().parent_path().parent_path() /
      "examples/element_test";
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (f.path().extension() != ".yaml") continue;
    ++n;
    EXPECT_NO_THROW((void)read_element_test(*InputFile::load(f.path().string()))) << f.path();
  }
  EXPECT_GE(n, 3);
}
