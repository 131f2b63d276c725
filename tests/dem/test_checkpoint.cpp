// A run killed at step k and resumed from its last checkpoint reaches the bitwise-identical
// final state and record series of an uninterrupted run, with frictional shear histories, wall
// histories, and bonds both intact and broken in play (issue 3 item 7).
#include "clastic/dem/io/checkpoint.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

using namespace clastic;
using namespace clastic::dem;

namespace {

// A 3 x 3 x 3 cube of touching balls, bonded, thrown at three free balls lying on a frictional
// floor under gravity:
// the impact breaks some bonds (weak in tension and shear), the rest stay intact, and balls
// slide on the floor and on each other with Coulomb friction.
std::string scene_text() {
  std::string balls;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        balls += fmt::format("    - [{}, {}, {}, 0.001, 0.5, 0, -3.0]\n", 0.004 + 0.002 * i,
                             0.004 + 0.002 * j, 0.0035 + 0.002 * k);
  for (int i = 0; i < 3; ++i) // free balls on the floor, under the falling cube
    balls += fmt::format("    - [{}, 0.006, 0.001, 0.001]\n", 0.0045 + 0.0021 * i);
  return "particles:\n  max_overlap: 1.0e-9\n  lo: [0, 0, 0]\n  hi: [0.02, 0.02, 0.02]\n  "
         "balls:\n" +
         balls +
         R"(contact: {kn: 1.0e4, ks: 8.0e3, friction: 0.4, gamma_n: 2.0e4}
bonds: {kn: 1.0e4, ks: 8.0e3, normal_strength: 0.15, shear_strength: 0.08, gap: 1.0e-9}
walls:
  - {point: [0, 0, 0], normal: [0, 0, 1], kn: 2.0e4, ks: 1.0e4, friction: 0.5}
gravity: {gz: -9.81}
damping: {alpha: 0.5}
time: {dt: 2.0e-6}
run: {steps: 3000, measure_every: 50, checkpoint_every: 600}
)";
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

} // namespace

TEST(Checkpoint, ResumeAfterKillIsBitwiseIdentical) {
  const auto input = InputFile::parse(scene_text(), "cube.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "clastic_test_checkpoint";
  std::filesystem::create_directories(dir);
  const std::string ckpt = (dir / "run.ckpt").string();
  std::filesystem::remove(ckpt);
  const Log quiet(Verbosity::Quiet);

  Scene a = read_scene(*input);
  a.system.init();
  RunState sa;
  ASSERT_TRUE(run_scene(a, sa, RunOutput{}, quiet));

  Scene b = read_scene(*input);
  b.system.init();
  RunState sb;
  RunOutput out;
  out.checkpoint = ckpt;
  out.stop_at_step = 1500; // killed 300 steps after the checkpoint at 1200
  ASSERT_FALSE(run_scene(b, sb, out, quiet));

  Scene c = read_scene(*input);
  RunState sc;
  read_checkpoint(ckpt, c, sc);
  ASSERT_EQ(c.system.step_count(), 1200);
  // The checkpointed state has what the test is about: frictional histories and both bond states.
  bool any_shear = false;
  for (const Vec3& u : c.system.shear_history())
    any_shear = any_shear || !(u == Vec3{});
  EXPECT_TRUE(any_shear) << c.system.pairs().size() << " pairs, " << c.system.break_events().size()
                         << " breaks, " << c.system.bonds.n_intact() << "/" << c.system.bonds.size()
                         << " intact";
  EXPECT_GT(c.system.bonds.n_intact(), 0u);
  EXPECT_LT(c.system.bonds.n_intact(), c.system.bonds.size());
  out.stop_at_step = -1;
  ASSERT_TRUE(run_scene(c, sc, out, quiet));

  const System& x = a.system;
  const System& y = c.system;
  EXPECT_EQ(x.step_count(), y.step_count());
  EXPECT_TRUE(same_bits(x.balls.x, y.balls.x));
  EXPECT_TRUE(same_bits(x.balls.v, y.balls.v));
  EXPECT_TRUE(same_bits(x.balls.w, y.balls.w));
  EXPECT_TRUE(same_bits(x.balls.f, y.balls.f));
  EXPECT_TRUE(same_bits(x.shear_history(), y.shear_history()));
  EXPECT_TRUE(same_bits(x.bonds.us, y.bonds.us));
  EXPECT_TRUE(same_bits(x.bonds.alive, y.bonds.alive));
  EXPECT_EQ(x.break_events().size(), y.break_events().size());
  EXPECT_GT(x.break_events().size(), 0u);
  EXPECT_EQ(x.n_rebuilds(), y.n_rebuilds());
  EXPECT_EQ(std::memcmp(&x.energy(), &y.energy(), sizeof(EnergyLedger)), 0);
  ASSERT_EQ(sa.series.rows(), sc.series.rows());
  for (std::size_t k = 0; k < kSeriesNames.size(); ++k)
    EXPECT_TRUE(same_bits(sa.series.col[k], sc.series.col[k])) << kSeriesNames[k];
  EXPECT_TRUE(same_bits(sa.series.sigma, sc.series.sigma));
  EXPECT_TRUE(same_bits(sa.series.sigma_wall, sc.series.sigma_wall));
  std::filesystem::remove_all(dir);
}

TEST(Checkpoint, ForeignSceneAndCorruptFilesRejected) {
  const auto input = InputFile::parse(scene_text(), "cube.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "clastic_test_checkpoint2";
  std::filesystem::create_directories(dir);
  const std::string ckpt = (dir / "run.ckpt").string();
  Scene a = read_scene(*input);
  a.system.init();
  RunState st;
  write_checkpoint(ckpt, a, st);
  Scene other = read_scene(*InputFile::parse(scene_text() + "# edited\n", "cube.yaml"));
  RunState so;
  EXPECT_THROW(read_checkpoint(ckpt, other, so), InputError);
  // Truncated: an IoError, not a crash or a silently partial state.
  const auto size = std::filesystem::file_size(ckpt);
  std::filesystem::resize_file(ckpt, size / 2);
  Scene b = read_scene(*input);
  EXPECT_THROW(read_checkpoint(ckpt, b, so), IoError);
  EXPECT_THROW(read_checkpoint((dir / "missing.ckpt").string(), b, so), IoError);
  std::filesystem::remove_all(dir);
}

// Integrity (docs/input-checks.md): one flipped bit anywhere, in the scene text, in the middle
// of the state's doubles, in its last byte or in the checksum itself, is an IoError naming the
// file, never a silently different state.
TEST(Checkpoint, AFlippedByteAnywhereIsAnIoErrorNamingTheFile) {
  const auto input = InputFile::parse(scene_text(), "cube.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "clastic_test_checkpoint3";
  std::filesystem::create_directories(dir);
  const std::string ckpt = (dir / "run.ckpt").string();
  Scene a = read_scene(*input);
  a.system.init();
  a.system.run(50);
  RunState st;
  write_checkpoint(ckpt, a, st);
  std::string bytes;
  {
    std::ifstream in(ckpt, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 1000u);
  {
    Scene b = read_scene(*input);
    RunState sb;
    ASSERT_NO_THROW(read_checkpoint(ckpt, b, sb)); // the intact file loads
  }
  for (const std::size_t at :
       {std::size_t(60), bytes.size() / 2, bytes.size() - 9, bytes.size() - 1}) {
    std::string bad = bytes;
    bad[at] = char(bad[at] ^ 0x04);
    std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << bad;
    Scene b = read_scene(*input);
    RunState sb;
    try {
      read_checkpoint(ckpt, b, sb);
      ADD_FAILURE() << "a checkpoint with byte " << at << " flipped was accepted";
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(ckpt + ": checkpoint corrupt (FNV-1a 64 checksum"), std::string::npos) << m;
    }
  }
  std::filesystem::remove_all(dir);
}
