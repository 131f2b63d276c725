// The record of a DEM run has the expected datasets with their glossary units, and its series
// agree with the physics of the scene: a bonded pair pulled apart breaks once, in tension, at
// its tensile strength (PFC contact bond, docs/dem.md).
#include "clastic/dem/io/run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace clastic;
using namespace clastic::dem;

namespace {
const char* kPair = R"(particles:
  lo: [-0.01, -0.01, -0.01]
  hi: [0.01, 0.01, 0.01]
  balls:
    - [-0.001, 0, 0, 0.001, -0.01, 0, 0]
    - [0.001, 0, 0, 0.001, 0.01, 0, 0]
contact: {kn: 1.0e5}
bonds: {kn: 1.0e5, ks: 1.0e5, normal_strength: 0.01, shear_strength: 0.01}
time: {dt: 1.0e-7}
run: {steps: 30000, measure_every: 1000}
)";
} // namespace

TEST(Run, RecordLayoutUnitsAndBreakEvent) {
  const auto input = InputFile::parse(kPair, "pair.yaml");
  Scene sc = read_scene(*input);
  sc.system.init();
  RunState st;
  ASSERT_TRUE(run_scene(sc, st, RunOutput{}, Log(Verbosity::Quiet)));
  const auto path = (std::filesystem::temp_directory_path() / "clastic_test_run.h5").string();
  {
    RecordWriter w(path, "dem_run");
    w.provenance(input.get(), "test");
    write_run_record(w, sc, st);
    w.commit();
  }
  RecordReader r(path);
  for (const char* n : kSeriesNames)
    EXPECT_TRUE(r.has(std::string("series/") + n)) << n;
  EXPECT_EQ(r.attribute("series/p", "unit"), "Pa");
  EXPECT_EQ(r.attribute("series/time", "unit"), "s");
  EXPECT_EQ(r.attribute("series/kinetic_energy", "unit"), "J");
  EXPECT_EQ(r.attribute("breaks/normal_force", "unit"), "N");
  EXPECT_EQ(r.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
  EXPECT_EQ(r.attribute("/", "kind"), "dem_run");
  // 30000 steps at 1000 per row, plus the initial row.
  EXPECT_EQ(r.reals("series/step").size(), 31u);
  EXPECT_EQ(r.shape("series/sigma"), (std::vector<std::size_t>{31, 6}));
  EXPECT_EQ(r.shape("final/position"), (std::vector<std::size_t>{2, 3}));
  // One tensile break; the normal force at the break is at the strength within one step's
  // force increment, kn v_rel dt = 1e5 * 0.02 * 1e-7 = 2e-4 N (the law checks after the update).
  const auto mode = r.integers("breaks/mode");
  ASSERT_EQ(mode.size(), 1u);
  EXPECT_EQ(mode[0], 0);
  const auto f = r.reals("breaks/normal_force");
  EXPECT_LE(-f[0], 0.01 + 2e-4);
  EXPECT_GE(-f[0], 0.01);
  EXPECT_EQ(r.shape("breaks/ball_id"), (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(r.integers("breaks/ball_id"), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(r.integers("breaks/step").size(), 1u);
  EXPECT_EQ(r.integer_attribute("/", "n_balls"), 2);
  const auto intact = r.reals("series/bonds_intact");
  EXPECT_EQ(intact.front(), 1.0);
  EXPECT_EQ(intact.back(), 0.0);
  std::filesystem::remove(path);
}
