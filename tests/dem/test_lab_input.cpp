// `clastic lab` input files: a good file gives the stages and the fan; bad ones give messages
// with file:line, the key, the value and what is allowed.
#include "clastic/core/input.hpp"
#include "clastic/dem/lab/lab.hpp"
#include "clastic/dem/lab/lab_input.hpp"

#include <gtest/gtest.h>

namespace clastic::dem {
namespace {

// Line numbers matter: the tests below look for "lab.yaml:<line>".
const std::string kGood = R"(sample: {nx: 2, ny: 2, nz: 2}
grain: {cutoff_ratio: 1.0, seed: 3}
bond_strength: {scheme: constant}
lab: {measure_every: 10}
stages:
  - {type: isotropic, name: load, pressure: 4.0e+7}
  - {type: isotropic, name: unload, ocr: 2}
  - type: oedometer
    stop: {axial_strain: 0.05}
  - type: fan
    name: probes
    stop: {breakage_increment: 0.1, breakage_count: intact, wall_contact_lost: true}
    probes:
      - {name: g, dp: 0, dq: 1}
      - {name: h, dp: -1, dq: 1}
)";

std::string message_of(const std::string& text) {
  try {
    (void)read_lab_setup(*InputFile::parse(text, "lab.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto k = s.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  return s.replace(k, from.size(), to);
}

TEST(LabInput, GoodFileGivesStagesAndFan) {
  const LabSetup s = read_lab_setup(*InputFile::parse(kGood, "lab.yaml"));
  ASSERT_EQ(s.stages.size(), 3u);
  EXPECT_EQ(s.stages[0].kind, StageKind::Isotropic);
  EXPECT_EQ(s.stages[0].pressure, 4e7);
  EXPECT_EQ(s.stages[1].ocr, 2.0);
  EXPECT_EQ(s.stages[2].kind, StageKind::Oedometer);
  EXPECT_EQ(s.stages[2].name, "oedometer2");
  EXPECT_EQ(s.stages[2].stop.axial_strain, 0.05);
  ASSERT_EQ(s.fan.size(), 2u);
  EXPECT_EQ(s.fan[1].name, "h");
  EXPECT_EQ(s.fan[1].stop.breakage_count, BreakageCount::Intact);
  EXPECT_TRUE(s.fan[1].stop.wall_contact_lost);
  EXPECT_EQ(s.grid.n[0], 2);
  EXPECT_EQ(s.control.measure_every, 10);
}

TEST(LabInput, UnknownStageTypeNamedWithLine) {
  const std::string m = message_of(replaced(kGood, "type: oedometer", "type: oedometr"));
  EXPECT_NE(m.find("lab.yaml:8"), std::string::npos) << m;
  EXPECT_NE(m.find("oedometr"), std::string::npos) << m;
  EXPECT_NE(m.find("isotropic, probe, fan"), std::string::npos) << m;
}

TEST(LabInput, StrainControlOnAPathWhereSigma1FallsIsRejected) {
  const std::string m = message_of(
      replaced(kGood, "{name: h, dp: -1, dq: 1}", "{name: h, dp: -1, dq: 1, control: strain}"));
  EXPECT_NE(m.find("lab.yaml:15"), std::string::npos) << m;
  EXPECT_NE(m.find("control"), std::string::npos) << m;
  EXPECT_NE(m.find("control: stress"), std::string::npos) << m;
}

TEST(LabInput, RelationsBetweenKeys) {
  // pressure and ocr together
  std::string m =
      message_of(replaced(kGood, "name: unload, ocr: 2", "name: unload, ocr: 2, pressure: 1.0e+6"));
  EXPECT_NE(m.find("lab.yaml:7"), std::string::npos) << m;
  EXPECT_NE(m.find("exactly one of pressure, ocr"), std::string::npos) << m;
  // no stop criterion on a loading stage
  m = message_of(replaced(kGood, "    stop: {axial_strain: 0.05}\n", ""));
  EXPECT_NE(m.find("stop"), std::string::npos) << m;
  EXPECT_NE(m.find("lab.yaml:8"), std::string::npos) << m;
  // a repeated probe name
  m = message_of(replaced(kGood, "{name: h,", "{name: g,"));
  EXPECT_NE(m.find("unique"), std::string::npos) << m;
  EXPECT_NE(m.find("lab.yaml:15"), std::string::npos) << m;
  // a fan before another stage
  m = message_of(kGood + "  - {type: isotropic, pressure: 1.0e+6}\n");
  EXPECT_NE(m.find("last stage"), std::string::npos) << m;
  EXPECT_NE(m.find("lab.yaml:10"), std::string::npos) << m;
  // breakage_count without an increment
  m = message_of(replaced(kGood, "breakage_increment: 0.1, ", ""));
  EXPECT_NE(m.find("breakage_count"), std::string::npos) << m;
  // zero direction
  m = message_of(replaced(kGood, "{name: g, dp: 0, dq: 1}", "{name: g, dp: 0, dq: 0}"));
  EXPECT_NE(m.find("(0, 0)"), std::string::npos) << m;
  EXPECT_NE(m.find("lab.yaml:14"), std::string::npos) << m;
}

TEST(LabInput, BadValuesNamedWithAllowedRange) {
  std::string m = message_of(replaced(kGood, "ocr: 2", "ocr: 0.5"));
  EXPECT_NE(m.find("stages[1].ocr"), std::string::npos) << m;
  EXPECT_NE(m.find("0.5"), std::string::npos) << m;
  m = message_of(replaced(kGood, "axial_strain: 0.05", "axial_strian: 0.05"));
  EXPECT_NE(m.find("axial_strian"), std::string::npos) << m;
  EXPECT_NE(m.find("lab.yaml:9"), std::string::npos) << m;
  m = message_of(replaced(kGood, "sample: {nx: 2, ny: 2, nz: 2}", "sample: {nx: 2, file: s.h5}"));
  EXPECT_NE(m.find("nx"), std::string::npos) << m;
  EXPECT_NE(m.find("lab.yaml:1"), std::string::npos) << m;
}

TEST(LabInput, TheGridGrainsCarryTheirContactLawAndWallFrictionIsNamedSo) {
  // grain.law reaches the grid sample's engine (lab_grid.cpp builds the grains' own law).
  const LabSetup s = read_lab_setup(*InputFile::parse(
      replaced(kGood, "grain: {cutoff_ratio: 1.0, seed: 3}",
               "grain: {cutoff_ratio: 1.0, seed: 3, law: hertz_mindlin, young_modulus: 7.0e10}"),
      "lab.yaml"));
  const Sample g = grid_sample(s.grid, s.control.walls);
  ASSERT_TRUE(std::holds_alternative<HertzMindlinContact>(g.system.contact_law()));
  EXPECT_EQ(std::get<HertzMindlinContact>(g.system.contact_law()).young, 7.0e10);
  // The walls' friction is wall_friction, as friction is everywhere else.
  EXPECT_EQ(message_of(replaced(kGood, "lab: {measure_every: 10}",
                                "lab: {measure_every: 10, wall_mu: 0.2}")),
            "lab.yaml:4: lab.wall_mu: this key was renamed to lab.wall_friction");
}

} // namespace
} // namespace clastic::dem
