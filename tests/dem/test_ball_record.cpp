// Ball records (dem/ball_csv.hpp, docs/dem-scenes.md "Ball files"): the committed granular20k
// initial state (examples/bench/README.md) reads as the CSV it was packed from, numbers that a
// decimal form finds awkward come back bitwise, and pass timing leaves the run unchanged.
#include "clastic/core/error.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/engine/system.hpp"
#include "clastic/dem/io/ball_csv.hpp"
#include "clastic/dem/io/granular20k.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>

using namespace clastic;
using namespace clastic::dem;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("clastic_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::uint64_t bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

// FNV-1a over each ball's id, x y z, radius, density, vx vy vz (64-bit words, ball order).
std::uint64_t checksum(const BallFile& f) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](std::uint64_t u) { h = (h ^ u) * 1099511628211ULL; };
  const auto& p = f.balls;
  for (std::size_t b = 0; b < p.size(); ++b) {
    mix(std::uint64_t(p.id[b]));
    for (int k = 0; k < 3; ++k)
      mix(bits(p.x[b][k]));
    mix(bits(p.r[b]));
    mix(bits(f.density[b]));
    for (int k = 0; k < 3; ++k)
      mix(bits(p.v[b][k]));
  }
  return h;
}

bool same(const BallFile& a, const BallFile& b) {
  if (a.balls.size() != b.balls.size() || a.box.periodic != b.box.periodic) return false;
  for (int k = 0; k < 3; ++k)
    if (bits(a.box.lo[k]) != bits(b.box.lo[k]) || bits(a.box.hi[k]) != bits(b.box.hi[k]))
      return false;
  return checksum(a) == checksum(b);
}

const std::string kGranular = std::string(CLASTIC_SOURCE_DIR) + "/" + granular20k::initial_file;

} // namespace

TEST(BallRecord, CommittedGranular20kStateReads) {
  const BallFile f = read_ball_file(kGranular);
  ASSERT_EQ(f.balls.size(), 20000u);
  EXPECT_EQ(f.box.periodic, (std::array<bool, 3>{true, true, true}));
  // The CSV's box line: 0.0 0.03 0.0 0.03 0.0 0.0384 (literals are read correctly rounded, as
  // from_chars reads the CSV).
  EXPECT_EQ(bits(f.box.lo.x), bits(0.0));
  EXPECT_EQ(bits(f.box.hi.x), bits(0.03));
  EXPECT_EQ(bits(f.box.hi.y), bits(0.03));
  EXPECT_EQ(bits(f.box.hi.z), bits(0.0384));
  // First, middle and last rows of the CSV, bitwise.
  const auto& p = f.balls;
  EXPECT_EQ(p.id[0], 1);
  EXPECT_EQ(bits(p.x[0].x), bits(6.220198003656e-04));
  EXPECT_EQ(bits(p.x[0].z), bits(6.457260223812e-04));
  EXPECT_EQ(bits(p.v[0].x), bits(8.814627190213e-02));
  EXPECT_EQ(p.id[9999], 10000);
  EXPECT_EQ(bits(p.x[9999].z), bits(1.863403787200e-02));
  EXPECT_EQ(bits(p.v[9999].y), bits(-1.927524874630e-02));
  EXPECT_EQ(p.id[19999], 20000);
  EXPECT_EQ(bits(p.x[19999].y), bits(2.939856883270e-02));
  EXPECT_EQ(bits(p.v[19999].z), bits(-1.789159262604e-02));
  for (std::size_t b = 0; b < p.size(); ++b) {
    ASSERT_EQ(bits(p.r[b]), bits(5.0e-4)) << b;
    ASSERT_EQ(bits(f.density[b]), bits(2500.0)) << b;
  }
  // Every number: the checksum of the CSV's values parsed to double (examples/bench/README.md).
  EXPECT_EQ(checksum(f), 0x12979df1bb9a0a21ULL);
}

TEST(BallRecord, AwkwardNumbersComeBackBitwise) {
  BallFile f;
  f.box.lo = {-1.0, 0.1, 1.0 / 3.0};
  f.box.hi = {1e-300, 0.3, 4.0};
  f.box.periodic = {true, false, true};
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double big = std::numeric_limits<double>::max();
  const Vec3 xs[] = {{0.1, -0.0, 1.0 / 3.0},
                     {tiny, -tiny, big},
                     {-big, 3.141592653589793, 1e22},
                     {0.0, 2.0e-308, -123456789.0125}};
  const double r[] = {0.5e-3, 1.0 / 7.0, 1e-12, 0.2};
  const double rho[] = {2500.0, 2650.0, 0.1, 1e4};
  for (int b = 0; b < 4; ++b) {
    f.balls.add(10 * b - 7, xs[b], r[b], rho[b], xs[3 - b]);
    f.density.push_back(rho[b]);
  }
  const std::string path = temp_path("awkward.h5");
  write_ball_record(path, f, "test");
  const BallFile g = read_ball_file(path);
  EXPECT_TRUE(same(f, g));
  EXPECT_TRUE(std::signbit(g.balls.x[0].y)); // -0 stays -0
  for (std::size_t b = 0; b < 4; ++b)
    EXPECT_EQ(bits(g.balls.m[b]), bits(f.balls.m[b]));
  const RecordReader rr(path);
  EXPECT_EQ(rr.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
  EXPECT_EQ(rr.attribute("/", "kind"), "ball_state");
  EXPECT_EQ(rr.attribute("/", "source"), "test");
  std::filesystem::remove(path);
}

TEST(BallRecord, CsvAndRecordReadTheSame) {
  const std::string csv = temp_path("balls.csv");
  {
    std::ofstream o(csv);
    o << "# box 0.0 0.01 0.0 0.01 0.0 0.02 periodic xy\nid,x,y,z,radius,density,vx,vy,vz\n"
         "1,1.0e-3,2.0e-3,3.0e-3,5.0e-4,2500.0,0.1,-0.2,3.0e-1\n"
         "2,4.25e-3,5.0e-3,6.000000000001e-3,5.0e-4,2500.0,0,0,-0.0\n";
  }
  const BallFile a = read_ball_file(csv);
  const std::string rec = temp_path("balls.h5");
  write_ball_record(rec, a, "balls.csv");
  const BallFile b = read_ball_file(rec);
  EXPECT_TRUE(same(a, b));
  EXPECT_EQ(b.box.periodic, (std::array<bool, 3>{true, true, false}));
  // The dataset precision: radius and density need 1 and 2 digits, positions 13.
  const RecordReader rr(rec);
  EXPECT_EQ(rr.integers("balls/radius/significand"), (std::vector<std::int64_t>{5, 5}));
  EXPECT_EQ(rr.integers("balls/radius/exponent"), (std::vector<std::int64_t>{-4, -4}));
  EXPECT_EQ(rr.integers("balls/density/significand"), (std::vector<std::int64_t>{25, 25}));
  EXPECT_EQ(rr.integers("balls/position/significand").size(), 6u);
  std::filesystem::remove(csv);
  std::filesystem::remove(rec);
}

TEST(BallRecord, NotABallRecordIsAnInputError) {
  const std::string path = temp_path("other.h5");
  {
    RecordWriter w(path, "dem_run");
    w.commit();
  }
  EXPECT_THROW((void)read_ball_file(path), InputError);
  std::filesystem::remove(path);
}

TEST(PassTiming, CountsTheStepsAndLeavesTheRunBitwise) {
  const BallFile f = read_ball_file(kGranular);
  // Phase A squeezed into 60 steps, so that pairs are listed (the loose start has none).
  System a, b;
  granular20k::setup(a, f, 0.1e-3, 60);
  granular20k::setup(b, f, 0.1e-3, 60);
  a.init();
  b.init();
  b.set_pass_timing(true);
  a.run(60);
  b.run(60);
  const auto& t = b.pass_times();
  EXPECT_EQ(t.steps, 60);
  EXPECT_GT(a.pairs().size(), 0u);
  EXPECT_EQ(a.pass_times().steps, 0);
  EXPECT_EQ(t.bond_steps, 0.0);
  EXPECT_GT(t.pair_steps, 0.0);
  EXPECT_GT(t.contacts, 0.0);
  EXPECT_GT(t.drift, 0.0);
  EXPECT_GE(t.total(), t.contacts + t.drift);
  for (std::size_t i = 0; i < a.balls.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(bits(a.balls.x[i][k]), bits(b.balls.x[i][k]));
      ASSERT_EQ(bits(a.balls.v[i][k]), bits(b.balls.v[i][k]));
    }
  b.reset_pass_times();
  EXPECT_EQ(b.pass_times().steps, 0);
}
