// The declared `grain` section: values, defaults and clear errors for bad grain definitions.
#include "clastic/core/input.hpp"
#include "clastic/dem/grains/grain.hpp"

#include <gtest/gtest.h>

using namespace clastic;
using namespace clastic::dem;

namespace {

std::string error_of(const std::string& yaml) {
  auto f = InputFile::parse(yaml, "grain.yaml");
  try {
    (void)grain_spec_from(f->root().child("grain").read(grain_param_table()));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(GrainParams, DefaultsAreTheHcp57GrainOfThePaper) {
  const auto s = grain_spec_from(grain_param_table().defaults());
  EXPECT_EQ(s.lattice, Lattice::Hcp);
  EXPECT_EQ(s.cutoff_ratio, 2.0);
  EXPECT_EQ(s.omit_fraction, 0.0);
  EXPECT_EQ(s.orientation, Orientation::Random);
  const auto g = build_grain(s, 1);
  EXPECT_EQ(g.n_balls(), 57u);
  EXPECT_EQ(g.bonds.size(), 228u);
}

TEST(GrainParams, ReadsAGrain) {
  auto f = InputFile::parse("grain:\n  lattice: sc\n  cutoff_ratio: 2.2360679775\n"
                            "  ball_diameter: 2e-4\n  orientation: axial\n",
                            "ok.yaml");
  const auto s = grain_spec_from(f->root().child("grain").read(grain_param_table()));
  EXPECT_EQ(s.lattice, Lattice::SimpleCubic);
  EXPECT_EQ(s.orientation, Orientation::Axial);
  const auto g = build_grain(s, 1);
  EXPECT_EQ(g.bonds.size(), 108u);
  EXPECT_DOUBLE_EQ(g.radius, 1e-4);
}

TEST(GrainParams, BadGrainDefinitionsGetClearErrors) {
  auto msg = error_of("grain:\n  cutoff_ratio: 0.9\n");
  EXPECT_NE(msg.find("grain.yaml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("grain.cutoff_ratio"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[1, 10]"), std::string::npos) << msg;
  msg = error_of("grain:\n  lattice: bcc\n");
  EXPECT_NE(msg.find("'bcc'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("one of: hcp, sc, fcc"), std::string::npos) << msg;
  msg = error_of("grain:\n  omit_fraction: 0.95\n");
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  msg = error_of("grain:\n  omit_fraction: -0.1\n");
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  // 0.9 of the 7 balls of an SC grain with cutoff d leaves 1: not a grain.
  msg = error_of("grain:\n  lattice: sc\n  cutoff_ratio: 1\n  omit_fraction: 0.9\n");
  EXPECT_NE(msg.find("grain.yaml:4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("removes 6 of the 7 balls"), std::string::npos) << msg;
  msg = error_of("grain:\n  ball_diameter: 0\n");
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  msg = error_of("grain:\n  cutof_ratio: 2\n");
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
}
