// The `clastic prepare` input (sample_params.cpp): bad inputs are errors with file:line, key,
// value and what is allowed; nothing is silently fixed.
#include "clastic/core/input.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"

#include <gtest/gtest.h>

using namespace clastic;
using namespace clastic::dem;

namespace {

const char* kHead = "grain:\n  seed: 3\nbond_strength:\n  scheme: flaws\nsample:\n";

std::string error_of(const std::string& sample_lines) {
  auto f = InputFile::parse(std::string(kHead) + sample_lines, "prep.yaml");
  try {
    (void)read_prepare_setup(*f);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_has(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
}

} // namespace

TEST(SampleInput, DefaultsAreThePapersPreparation) {
  auto f = InputFile::parse(kHead + std::string("  n_grains: 30\n"), "prep.yaml");
  const PrepareSetup s = read_prepare_setup(*f);
  EXPECT_EQ(s.sample.n_grains, 30);
  EXPECT_EQ(s.sample.e0, 0.5);               // paper: macro void ratio 0.5
  EXPECT_EQ(s.sample.stiffness_factor, 100); // paper: normal stiffness x100
  EXPECT_LT(s.sample.exo_ratio, 1.0);        // paper: exo-spheres slightly smaller
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.values.size(), 3u);
}

TEST(SampleInput, ImpossibleVoidRatioNamesTheLimit) {
  // exo_ratio 0.95, e0 = 0.1: exo-spheres would fill 0.857^... = 0.779 of the box, beyond the
  // densest sphere packing 0.7405; the limit is e0 > 0.95^3 / 0.7405 - 1 = 0.1579.
  const auto m = error_of("  n_grains: 30\n  e0: 0.1\n");
  expect_has(m, "prep.yaml:7");
  expect_has(m, "sample.e0");
  expect_has(m, "0.1");
  expect_has(m, "e0 > 0.1579");
}

TEST(SampleInput, UnknownKeyIsAnError) {
  const auto m = error_of("  n_grains: 30\n  n_grain: 30\n");
  expect_has(m, "prep.yaml:7");
  expect_has(m, "n_grain");
}

TEST(SampleInput, NegativeOrZeroCountIsAnError) {
  for (const char* v : {"-5", "0"}) {
    const auto m = error_of(std::string("  n_grains: ") + v + "\n");
    expect_has(m, "prep.yaml:6");
    expect_has(m, "sample.n_grains");
    expect_has(m, v);
  }
}

TEST(SampleInput, OutOfRangeParametersAreErrors) {
  expect_has(error_of("  exo_ratio: 1.2\n"), "sample.exo_ratio");
  expect_has(error_of("  e0: -0.2\n"), "sample.e0");
  expect_has(error_of("  placement_fraction: 0.5\n"), "sample.placement_fraction");
  expect_has(error_of("  initial_stress: -1\n"), "sample.initial_stress");
  expect_has(error_of("  kinetic_tolerance: 0\n"), "sample.kinetic_tolerance");
  // A section the preparation does not read.
  auto f =
      InputFile::parse(std::string(kHead) + "  n_grains: 3\ncrush:\n  n_grains: 3\n", "prep.yaml");
  EXPECT_THROW((void)read_prepare_setup(*f), InputError);
}

TEST(SampleInput, ZeroInitialStressIsThePapersE0Box) {
  // initial_stress 0: the walls stay at the box of e0 (the paper's 1D sample carried no force
  // before about 15 % strain: seed paper section 4; docs/soil-samples.md).
  auto f = InputFile::parse(kHead + std::string("  initial_stress: 0\n"), "prep.yaml");
  EXPECT_EQ(read_prepare_setup(*f).sample.initial_stress, 0.0);
}
