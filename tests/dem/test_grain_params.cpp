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

TEST(GrainParams, TheBallsContactLawIsChosenPerGrainMaterial) {
  // Default: the seed paper's linear law, kn = ks = 4e6 N/m, friction 0.5, no dashpots.
  const auto lin = grain_spec_from(grain_param_table().defaults());
  ASSERT_TRUE(std::holds_alternative<LinearContact>(lin.material.contact));
  const auto& l = std::get<LinearContact>(lin.material.contact);
  EXPECT_EQ(l.kn, 4e6);
  EXPECT_EQ(l.ks, 4e6);
  EXPECT_EQ(l.friction, 0.5);
  EXPECT_EQ(l.gamma_n, 0.0);
  // Hertz-Mindlin: quartz-like balls; the friction keeps the grain's default.
  auto f = InputFile::parse("grain:\n  law: hertz_mindlin\n  young_modulus: 7.0e10\n"
                            "  poisson_ratio: 0.2\n",
                            "hm.yaml");
  const auto hm = grain_spec_from(f->root().child("grain").read(grain_param_table()));
  ASSERT_TRUE(std::holds_alternative<HertzMindlinContact>(hm.material.contact));
  const auto& h = std::get<HertzMindlinContact>(hm.material.contact);
  EXPECT_EQ(h.young, 7.0e10);
  EXPECT_EQ(h.poisson, 0.2);
  EXPECT_EQ(h.friction, 0.5);
  EXPECT_EQ(h.restitution, 1.0);
  // 4/3 E* with E* = E / (2 (1 - nu^2)) for identical balls (Johnson 1985).
  EXPECT_DOUBLE_EQ(h.kh, 4.0 / 3.0 * 7.0e10 / (2 * (1 - 0.04)));
  // A key of the other law is refused, naming it, and Hertz needs its modulus.
  auto msg = error_of("grain:\n  law: hertz_mindlin\n  young_modulus: 7.0e10\n  kn: 1.0e6\n");
  EXPECT_NE(msg.find("grain.yaml:4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("grain.kn"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a parameter of law linear"), std::string::npos) << msg;
  EXPECT_NE(msg.find("grain.law"), std::string::npos) << msg;
  msg = error_of("grain:\n  law: hertz_mindlin\n");
  EXPECT_NE(msg.find("grain.young_modulus"), std::string::npos) << msg;
  msg = error_of("grain:\n  young_modulus: 7.0e10\n");
  EXPECT_NE(msg.find("a parameter of law hertz_mindlin"), std::string::npos) << msg;
  msg = error_of("grain:\n  law: hookean\n");
  EXPECT_NE(msg.find("one of: linear, hertz_mindlin"), std::string::npos) << msg;
}
