// Checkpoints of laboratory runs (lab_checkpoint.hpp): a stage stopped after a checkpoint and
// resumed from it (on a sample rebuilt as the input would build it) gives bitwise the series and
// break events of the uninterrupted stage; a finished probe round-trips through its checkpoint;
// a checkpoint of another input, another probe or branch point, a truncated or foreign file is
// refused with a message naming the file and what differs. The whole program, kills included,
// is tests/app/lab_resume.cmake.
#include "test_lab_fixture.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/lab/lab_checkpoint.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

namespace clastic::dem {
namespace {

using testing::packed_sample;
using testing::small_control;

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

bool same_series(const LabSeries& a, const LabSeries& b) {
  for (std::size_t c = 0; c < a.col.size(); ++c)
    if (!same_bits(a.col[c], b.col[c])) return false;
  return same_bits(a.sigma, b.sigma) && same_bits(a.sigma_wall, b.sigma_wall);
}

/// Field by field (a BreakEvent has padding), doubles by their bits.
bool same_events(const std::vector<BreakEvent>& a, const std::vector<BreakEvent>& b) {
  if (a.size() != b.size()) return false;
  auto bits = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  for (std::size_t k = 0; k < a.size(); ++k) {
    const BreakEvent &x = a[k], &y = b[k];
    if (x.step != y.step || x.ball_i != y.ball_i || x.ball_j != y.ball_j || x.grain != y.grain ||
        x.mode != y.mode || !bits(x.time, y.time) || !bits(x.fn, y.fn) || !bits(x.fs, y.fs) ||
        !bits(x.position.x, y.position.x) || !bits(x.position.y, y.position.y) ||
        !bits(x.position.z, y.position.z))
      return false;
  }
  return true;
}

/// 1D compression at 200 /s: bonds break within a few hundred steps (the fixture's 5 N bonds).
Stage oedometer(long max_steps) {
  Stage st;
  st.kind = StageKind::Oedometer;
  st.name = "oed";
  st.strain_rate = 200;
  st.stop.max_steps = max_steps;
  return st;
}

LabCheckpoints checkpoints(const std::string& path) {
  LabCheckpoints ck;
  ck.path = path;
  ck.every = 300;
  ck.input_name = "lab.yaml";
  ck.input_text = "sample: {nx: 3}\nstages: []\n";
  return ck;
}

std::string temp(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(LabCheckpoint, AStageResumedFromItsCheckpointEqualsTheUninterruptedOneBitwise) {
  const auto& ps = packed_sample();
  const Stage st = oedometer(3000);
  const LabControl ctl = small_control();
  // Uninterrupted.
  Sample a = ps.sample;
  LabReference ra = ps.ref;
  LabSeries sa = ps.series;
  const StageResult res_a = run_stage(a, st, 1, ctl, ra, sa);

  // Checkpoint at every 300th step, stopped at 1000 steps into the stage (as a kill).
  const std::string path = temp("clastic_lab_stage.ckpt");
  const LabCheckpoints ck = checkpoints(path);
  Sample b = ps.sample;
  LabReference rb = ps.ref;
  LabSeries sb = ps.series;
  StageCursor cb;
  StageHooks hooks;
  long written = -1;
  const long stop = b.system.step_count() + 1000;
  hooks.after_step = [&](const StageCursor& c) {
    if (b.system.step_count() % ck.every == 0) {
      LabProgress p;
      p.stage = 1;
      p.cursor = c;
      p.length0 = rb.length0;
      p.max_p = rb.max_p;
      p.series = sb;
      write_lab_checkpoint(ck, b, p);
      written = b.system.step_count();
    }
    return b.system.step_count() < stop;
  };
  StageResult res_b;
  ASSERT_FALSE(run_stage(b, st, 1, ctl, rb, sb, cb, hooks, res_b));
  ASSERT_GT(written, ps.sample.system.step_count());
  ASSERT_LT(written, stop); // the resumed stage repeats the steps after the checkpoint

  // Resumed on the sample as the input builds it (the packed state), its System restored.
  Sample c = ps.sample;
  LabProgress p;
  read_lab_checkpoint(path, ck, c, p);
  EXPECT_EQ(c.system.step_count(), written);
  LabReference rc = ps.ref;
  rc.length0 = p.length0;
  rc.max_p = p.max_p;
  StageResult res_c;
  ASSERT_TRUE(run_stage(c, st, 1, ctl, rc, p.series, p.cursor, {}, res_c));
  EXPECT_TRUE(same_series(sa, p.series));
  EXPECT_TRUE(same_events(a.system.break_events(), c.system.break_events()));
  EXPECT_EQ(res_a.steps, res_c.steps);
  EXPECT_EQ(res_a.stop_reason, res_c.stop_reason);
  EXPECT_EQ(res_a.first_row, res_c.first_row);
  EXPECT_EQ(res_a.last_row, res_c.last_row);
  // The breaks cross the checkpoint, so the bond states were carried through it.
  std::size_t before = 0, after = 0;
  for (const auto& e : c.system.break_events())
    if (e.step > ps.sample.system.step_count()) (e.step <= written ? before : after) += 1;
  EXPECT_GT(before, 0u);
  EXPECT_GT(after, 0u);
  std::filesystem::remove(path);
}

TEST(LabCheckpoint, RefusesAnotherInputNamingTheLineThatDiffers) {
  const auto& ps = packed_sample();
  const std::string path = temp("clastic_lab_other.ckpt");
  LabCheckpoints ck = checkpoints(path);
  write_lab_checkpoint(ck, ps.sample, LabProgress{});
  ck.input_text = "sample: {nx: 4}\nstages: []\n";
  Sample s = ps.sample;
  LabProgress p;
  try {
    read_lab_checkpoint(path, ck, s, p);
    FAIL() << "a checkpoint of another input was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "lab.yaml");
    EXPECT_EQ(e.where().line, 1);
    EXPECT_NE(std::string(e.what()).find("line 1 is 'sample: {nx: 4}' here and 'sample: {nx: 3}'"),
              std::string::npos)
        << e.what();
  }
  // Another sample under the same input (a sample file replaced): named by what differs.
  ck = checkpoints(path);
  Sample other = ps.sample;
  other.n_grains += 1;
  EXPECT_THROW(read_lab_checkpoint(path, ck, other, p), InputError);
  std::filesystem::remove(path);
}

TEST(LabCheckpoint, RefusesTruncatedAndForeignFiles) {
  const auto& ps = packed_sample();
  const std::string path = temp("clastic_lab_trunc.ckpt");
  const LabCheckpoints ck = checkpoints(path);
  write_lab_checkpoint(ck, ps.sample, LabProgress{});
  const auto size = std::filesystem::file_size(path);
  for (const auto keep : {size - 1, size / 2, std::uintmax_t(40)}) {
    std::filesystem::resize_file(path, keep);
    Sample s = ps.sample;
    LabProgress p;
    try {
      read_lab_checkpoint(path, ck, s, p);
      FAIL() << "a checkpoint cut to " << keep << " bytes was accepted";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  std::ofstream(path) << "a text file, long enough to be read as a header";
  Sample s = ps.sample;
  LabProgress p;
  EXPECT_THROW(read_lab_checkpoint(path, ck, s, p), IoError);
  EXPECT_THROW(read_lab_checkpoint(temp("clastic_lab_missing.ckpt"), ck, s, p), IoError);
  std::filesystem::remove(path);
}

// Integrity (docs/input-checks.md): a flipped bit in the state, where no length or count
// check could see it, is an IoError naming the file (a resumed record once had sigma_wall
// 6.66e8 where 1.89e6 belongs).
TEST(LabCheckpoint, AFlippedByteIsAnIoErrorNamingTheFile) {
  // The grid sample as built (no packing: fast; the checksum does not care about the state).
  const Sample sample = grid_sample(testing::small_grid_spec(5.0), small_control().walls);
  const std::string path = temp("clastic_lab_flipped.ckpt");
  const LabCheckpoints ck = checkpoints(path);
  write_lab_checkpoint(ck, sample, LabProgress{});
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  {
    Sample s = sample;
    LabProgress p;
    ASSERT_NO_THROW(read_lab_checkpoint(path, ck, s, p)); // the intact file loads
  }
  for (const std::size_t at : {bytes.size() / 2, bytes.size() - 20}) {
    std::string bad = bytes;
    bad[at] = char(bad[at] ^ 0x40);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bad;
    Sample s = sample;
    LabProgress p;
    try {
      read_lab_checkpoint(path, ck, s, p);
      ADD_FAILURE() << "a checkpoint with byte " << at << " flipped was accepted";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": checkpoint corrupt"), std::string::npos)
          << e.what();
    }
  }
  std::filesystem::remove(path);
}

TEST(LabCheckpoint, AFinishedProbeRoundTripsAndBelongsToItsProbeAndBranch) {
  const auto& ps = packed_sample();
  const std::string path = temp("clastic_lab_probe.ckpt");
  const LabCheckpoints ck = checkpoints(path);
  Sample s = ps.sample;
  LabReference r = ps.ref;
  ProbeProgress done;
  done.branch_step = s.system.step_count();
  done.finished = true;
  lab_measure(s, r, 0, done.result.series);
  done.result.stage = run_stage(s, oedometer(400), 0, small_control(), r, done.result.series);
  done.result.breaks = s.system.break_events();
  write_probe_checkpoint(path, ck, "a", s, done);

  Sample t = ps.sample;
  ProbeProgress got;
  ASSERT_TRUE(read_probe_checkpoint(path, ck, "a", done.branch_step, t, got));
  EXPECT_TRUE(got.finished);
  EXPECT_TRUE(same_series(got.result.series, done.result.series));
  EXPECT_TRUE(same_events(got.result.breaks, done.result.breaks));
  EXPECT_EQ(got.result.stage.steps, done.result.stage.steps);
  EXPECT_EQ(got.result.stage.stop_reason, done.result.stage.stop_reason);
  EXPECT_THROW((void)read_probe_checkpoint(path, ck, "g", done.branch_step, t, got), InputError);
  EXPECT_THROW((void)read_probe_checkpoint(path, ck, "a", done.branch_step + 1, t, got),
               InputError);
  // The run's reader refuses a probe's file.
  LabProgress p;
  EXPECT_THROW(read_lab_checkpoint(path, ck, t, p), IoError);
  EXPECT_FALSE(read_probe_checkpoint(temp("clastic_lab_none.ckpt"), ck, "a", 0, t, got));
  std::filesystem::remove(path);
}

} // namespace
} // namespace clastic::dem
