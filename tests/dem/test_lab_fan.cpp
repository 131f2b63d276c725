// Probe fans: every probe from a copy of one state gives bitwise the same result run alone, on
// 1 or 2 threads, and (under mpirun -np 2, CTest dem.lab_fan_two_ranks) shared by two ranks.
// Also the byte round trip of a probe result and the record layout of a fan.
#include "test_lab_fixture.hpp"

#include "clastic/core/mpi.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/lab/lab_input.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace clastic::dem {
namespace {

using testing::packed_sample;
using testing::small_control;

std::vector<Stage> three_probes() {
  std::vector<Stage> v;
  const double dir[3][2] = {{1, 0}, {0, 1}, {-1, 1}}; // isotropic, constant p, dq/dp = -1
  const char* names[3] = {"a", "g", "h"};
  for (int k = 0; k < 3; ++k) {
    Stage s;
    s.kind = StageKind::Probe;
    s.name = names[k];
    s.dp = dir[k][0];
    s.dq = dir[k][1];
    s.strain_rate = 100;
    s.rate = 2e11;
    s.stop.axial_strain = 0.001;
    s.stop.q_max = 1.5e6;
    s.stop.breakage_increment = 0.01;
    s.stop.breakage_count = BreakageCount::Intact;
    s.stop.wall_contact_lost = true;
    s.stop.max_steps = 4000;
    v.push_back(s);
  }
  return v;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  // Empty vectors may have null data(): memcmp with a null pointer is undefined even for 0 bytes.
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expect_same(const ProbeResult& a, const ProbeResult& b, const std::string& what) {
  EXPECT_EQ(a.stage.stop_reason, b.stage.stop_reason) << what;
  EXPECT_EQ(a.stage.steps, b.stage.steps) << what;
  for (std::size_t c = 0; c < kLabColumns.size(); ++c)
    EXPECT_TRUE(same_bits(a.series.col[c], b.series.col[c])) << what << ": " << kLabColumns[c];
  EXPECT_TRUE(same_bits(a.series.sigma, b.series.sigma)) << what;
  EXPECT_TRUE(same_bits(a.series.sigma_wall, b.series.sigma_wall)) << what;
  ASSERT_EQ(a.breaks.size(), b.breaks.size()) << what;
  for (std::size_t k = 0; k < a.breaks.size(); ++k) {
    EXPECT_EQ(a.breaks[k].step, b.breaks[k].step);
    EXPECT_EQ(a.breaks[k].ball_i, b.breaks[k].ball_i);
    EXPECT_EQ(std::memcmp(&a.breaks[k].position, &b.breaks[k].position, sizeof(Vec3)), 0);
  }
}

// The rank count is the one ctest launched (CLASTIC_EXPECT_RANKS=2 for dem.lab_fan_two_ranks; 1
// without it): two singletons of another MPI's mpirun would run the fan alone and pass unseen.
TEST(LabFan, RunsOnTheLaunchedRankCount) {
  static const mpi::Session session;
  const char* expect = std::getenv("CLASTIC_EXPECT_RANKS");
  EXPECT_EQ(mpi::size(), expect ? std::atoi(expect) : 1);
}

TEST(LabFan, SameResultsAloneOnThreadsAndOnRanks) {
  static const mpi::Session session; // once per program; finalised at exit
  const auto& ps = packed_sample();
  const auto probes = three_probes();
  // Each probe alone, in this process, on a copy of the branch state.
  std::vector<ProbeResult> alone;
  for (std::size_t k = 0; k < probes.size(); ++k) {
    Sample s = ps.sample;
    LabReference r = ps.ref;
    r.length0 = box_size(s.system);
    ProbeResult pr;
    lab_measure(s, r, int(k), pr.series);
    pr.stage = run_stage(s, probes[k], int(k), small_control(), r, pr.series);
    const auto& ev = s.system.break_events();
    pr.breaks.assign(ev.begin() + std::ptrdiff_t(ps.sample.system.break_events().size()), ev.end());
    alone.push_back(pr);
  }
  // The three paths end for their own reasons (a and g by strain or breakage, h by q or walls).
  EXPECT_NE(alone[2].stage.stop_reason, "max_steps");
  const auto one = run_fan(ps.sample, probes, small_control(), ps.ref, 1);
  const auto two = run_fan(ps.sample, probes, small_control(), ps.ref, 2);
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(two.size(), 3u);
  const std::string ranks = std::to_string(mpi::size()) + " rank(s)";
  for (std::size_t k = 0; k < 3; ++k) {
    expect_same(alone[k], one[k], "alone vs 1 thread, " + ranks + ", probe " + probes[k].name);
    expect_same(alone[k], two[k], "alone vs 2 threads, " + ranks + ", probe " + probes[k].name);
  }
}

TEST(LabFan, ProbeResultBytesRoundTrip) {
  ProbeResult r;
  r.stage.name = "b";
  r.stage.stop_reason = "breakage";
  r.stage.steps = 17;
  r.series.col[lab_col("p")] = {1.5, -2.25, std::numeric_limits<double>::quiet_NaN()};
  r.series.sigma = {1, 2, 3, 4, 5, 6};
  BreakEvent e;
  e.step = 5;
  e.position = {1e-4, 2e-4, 3e-4};
  r.breaks = {e};
  const ProbeResult back = probe_from_bytes(to_bytes(r));
  expect_same(r, back, "round trip");
  EXPECT_EQ(back.stage.name, "b");
  // A truncated message is an error, not garbage.
  const std::string b = to_bytes(r);
  EXPECT_THROW((void)probe_from_bytes(b.substr(0, b.size() - 3)), IoError);
}

TEST(LabFan, RecordHoldsOneGroupPerProbe) {
  static const mpi::Session session;
  const auto& ps = packed_sample();
  LabSetup setup;
  setup.control = small_control();
  setup.fan = three_probes();
  setup.fan_name = "fan";
  LabRun run;
  run.series = ps.series;
  run.stages = {ps.packing};
  setup.stages = {testing::isotropic_stage(2e6)};
  run.probes = run_fan(ps.sample, setup.fan, setup.control, ps.ref, 2);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("lab_fan_" + std::to_string(mpi::rank()) + ".h5"))
          .string();
  {
    RecordWriter w(path, "lab");
    write_lab_record(w, setup, ps.sample, run);
    w.commit();
  }
  RecordReader r(path);
  EXPECT_EQ(r.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
  EXPECT_EQ(r.reals("series/step"), ps.series["step"]);       // int64, the same steps
  EXPECT_EQ(r.integer_attribute("/", "n_balls"), std::int64_t(ps.sample.system.balls.size()));
  EXPECT_EQ(r.reals("series/p").size(), ps.series.rows());
  EXPECT_EQ(r.shape("series/sigma_wall"), (std::vector<std::size_t>{ps.series.rows(), 6}));
  for (const auto& pr : run.probes) {
    const std::string g = "probes/" + pr.stage.name;
    EXPECT_EQ(r.reals(g + "/series/q"), pr.series["q"]);
    EXPECT_EQ(r.attribute("/" + g, "stop_reason"), pr.stage.stop_reason);
    EXPECT_TRUE(r.has(g + "/breaks/position"));
  }
  EXPECT_EQ(r.attribute("/probes/a", "control"), "strain");
  EXPECT_EQ(r.attribute("/probes/h", "control"), "stress");
  std::filesystem::remove(path);
}

} // namespace
} // namespace clastic::dem
