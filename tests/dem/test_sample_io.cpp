// Prepared samples on disk (sample_io.cpp): a written and read sample steps bitwise as the
// original; bad files are IoErrors.
#include "test_sample_fixture.hpp"

#include "clastic/core/error.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace clastic;
using namespace clastic::dem;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("clastic_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

template <class T> bool bitwise_equal(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

} // namespace

TEST(SampleIo, RoundTripStepsBitwiseLikeTheOriginal) {
  const PreparedSample prepared = sample_test::quick_sample(21);
  const Sample& orig = prepared.sample;
  const std::string path = temp_path("roundtrip.sample");
  write_sample(path, orig);
  Sample back = read_sample(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.n_grains, orig.n_grains);
  EXPECT_EQ(back.grain_diameter, orig.grain_diameter);
  EXPECT_EQ(back.ball_diameter, orig.ball_diameter);
  EXPECT_EQ(back.seed, orig.seed);
  EXPECT_EQ(back.input, orig.input);
  ASSERT_EQ(back.system.walls.size(), 6u);
  EXPECT_EQ(macro_void_ratio(back), macro_void_ratio(orig));
  // Step a copy of the original and the loaded sample alike: 500 steps under the servo walls,
  // then compare positions, spins, bond states and wall positions bit for bit.
  Sample copy = orig;
  for (int k = 0; k < 500; ++k) {
    copy.system.step();
    back.system.step();
  }
  EXPECT_TRUE(bitwise_equal(copy.system.balls.x, back.system.balls.x));
  EXPECT_TRUE(bitwise_equal(copy.system.balls.w, back.system.balls.w));
  EXPECT_TRUE(bitwise_equal(copy.system.bonds.us, back.system.bonds.us));
  EXPECT_TRUE(bitwise_equal(copy.system.bonds.alive, back.system.bonds.alive));
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_TRUE(copy.system.walls[k].point == back.system.walls[k].point);
  EXPECT_EQ(copy.system.dt(), back.system.dt());
  // And it did move: the test would not see a loaded sample that never steps.
  EXPECT_FALSE(bitwise_equal(copy.system.balls.x, orig.system.balls.x));
}

TEST(SampleIo, MissingForeignAndTruncatedFilesAreIoErrors) {
  EXPECT_THROW((void)read_sample(temp_path("does_not_exist.sample")), IoError);
  const std::string foreign = temp_path("foreign.sample");
  std::ofstream(foreign) << "grain:\n  seed: 1\n";
  EXPECT_THROW((void)read_sample(foreign), IoError);
  std::filesystem::remove(foreign);
  // Truncated: the first half of a valid file.
  const std::string path = temp_path("whole.sample");
  write_sample(path, sample_test::quick_sample(22).sample);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW((void)read_sample(path), IoError);
  std::filesystem::remove(path);
}

// Integrity (docs/input-checks.md): one flipped bit in a sample file, in its header, in the
// middle of the state or in the checksum, is an IoError naming the file (a sample with a
// flipped byte once gave a wholly different run with exit 0).
TEST(SampleIo, AFlippedByteIsAnIoErrorNamingTheFile) {
  const std::string path = temp_path("flipped.sample");
  write_sample(path, sample_test::quick_sample(22).sample);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 1000u);
  ASSERT_NO_THROW((void)read_sample(path));
  for (const std::size_t at : {std::size_t(30), bytes.size() / 2, bytes.size() - 1}) {
    std::string bad = bytes;
    bad[at] = char(bad[at] ^ 0x10);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bad;
    try {
      (void)read_sample(path);
      ADD_FAILURE() << "a sample with byte " << at << " flipped was accepted";
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path + ": sample file corrupt (FNV-1a 64 checksum"), std::string::npos) << m;
    }
  }
  std::filesystem::remove(path);
}
