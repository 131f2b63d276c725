// A bond_strength section beside sample.file redraws the sample's strengths as the sample's own
// builder drew them (lab_input.hpp, redraw_bond_strengths): the reference is the grid builder's
// draw (grid_sample), which comes from the same per-grain seeds by its own code path.
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/dem/lab/lab_input.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace clastic::dem {
namespace {

GridSampleSpec small_grid(StrengthScheme scheme, double strength) {
  GridSampleSpec g;
  g.n = {2, 2, 1};
  g.seed = 17;
  g.grain.ball_diameter = 1e-4;
  g.grain.cutoff_ratio = 1.0; // 13 balls, 36 bonds per grain
  g.bonds.scheme = scheme;
  g.bonds.normal_strength = strength;
  g.bonds.shear_strength = 0.8 * strength;
  return g;
}

TEST(LabStrengths, RedrawWithTheSameSchemeGivesTheBuildersStrengthsBitwise) {
  const LabWalls walls;
  const Sample flawed = grid_sample(small_grid(StrengthScheme::Flaws, 5.0), walls);
  Sample s = grid_sample(small_grid(StrengthScheme::Constant, 2.0), walls);
  ASSERT_EQ(s.system.bonds.size(), flawed.system.bonds.size());
  ASSERT_GT(s.system.bonds.size(), 4u * 30u);
  redraw_bond_strengths(s, small_grid(StrengthScheme::Flaws, 5.0).bonds);
  std::size_t weak = 0;
  for (std::size_t k = 0; k < s.system.bonds.size(); ++k) {
    EXPECT_EQ(s.system.bonds.normal_strength[k], flawed.system.bonds.normal_strength[k]) << k;
    EXPECT_EQ(s.system.bonds.shear_strength[k], flawed.system.bonds.shear_strength[k]) << k;
    weak += s.system.bonds.normal_strength[k] < 5.0 ? 1 : 0;
  }
  EXPECT_GT(weak, 0u); // the flaw scheme did act (flawed bonds at 5 % of 5 N)
}

TEST(LabStrengths, RedrawToConstantGivesEveryBondThatStrength) {
  Sample s = grid_sample(small_grid(StrengthScheme::Flaws, 5.0), LabWalls{});
  redraw_bond_strengths(s, small_grid(StrengthScheme::Constant, 1e6).bonds);
  for (std::size_t k = 0; k < s.system.bonds.size(); ++k) {
    EXPECT_EQ(s.system.bonds.normal_strength[k], 1e6);
    EXPECT_EQ(s.system.bonds.shear_strength[k], 0.8e6);
  }
}

TEST(LabStrengths, BrokenBondRefused) {
  Sample s = grid_sample(small_grid(StrengthScheme::Constant, 2.0), LabWalls{});
  s.system.bonds.alive[3] = 0;
  try {
    redraw_bond_strengths(s, small_grid(StrengthScheme::Constant, 1.0).bonds);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("broken"), std::string::npos) << e.what();
  }
}

TEST(LabStrengths, InputAcceptsBondStrengthBesideAFileButNotGrain) {
  const std::string base = R"(sample: {file: lab_strengths_test.sample}
bond_strength: {scheme: constant, normal_strength: 3}
stages:
  - {type: isotropic, pressure: 1.0e+6}
)";
  // The file must exist for the reader; an empty one suffices (it is not opened here).
  {
    FILE* f = std::fopen("lab_strengths_test.sample", "w");
    ASSERT_NE(f, nullptr);
    std::fclose(f);
  }
  const LabSetup s = read_lab_setup(*InputFile::parse(base, "lab.yaml"));
  ASSERT_TRUE(s.strength_override.has_value());
  EXPECT_EQ(s.strength_override->scheme, StrengthScheme::Constant);
  EXPECT_EQ(s.strength_override->normal_strength, 3.0);
  try {
    (void)read_lab_setup(*InputFile::parse(base + "grain: {seed: 2}\n", "lab.yaml"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("grain"), std::string::npos) << m;
    EXPECT_NE(m.find("carries its grains"), std::string::npos) << m;
  }
  std::remove("lab_strengths_test.sample");
}

} // namespace
} // namespace clastic::dem
