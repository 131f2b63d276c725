// Reliability checks of DEM inputs and runs (docs/input-checks.md): non-finite or far-away
// geometry is an input error before any grid is built, a fixed time step above the critical
// one is refused, a ball leaving the domain or a state going non-finite stops the run naming
// the step, the ball and the quantity, and the neighbour grid stays bounded.
#include "clastic/dem/engine/neighbor.hpp"
#include "clastic/dem/io/scene.hpp"

#include "dem_fixtures.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <unistd.h>
#include <vector>

using namespace clastic;
using namespace clastic::dem;

namespace {

// Two balls of radius 1 mm, density 2650, kn = 1e4 N/m, in an open 1 cm box.
std::string scene(const std::string& ball1, const std::string& extra = "") {
  return "particles:\n  lo: [0, 0, 0]\n  hi: [0.01, 0.01, 0.01]\n  balls:\n"
         "    - [0.002, 0.005, 0.005, 0.001]\n    - " +
         ball1 + "\ncontact: {kn: 1.0e4}\nrun: {steps: 10}\n" + extra;
}

std::string read_error(const std::string& text) {
  try {
    (void)read_scene(*InputFile::parse(text, "scene.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("clastic_checks_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

} // namespace

TEST(InputChecks, NonFiniteBallCentreOrVelocityInTheSceneIsNamed) {
  for (const std::string bad : {".nan", ".inf", "-.inf"}) {
    const std::string m = read_error(scene("[" + bad + ", 0.005, 0.005, 0.001]"));
    EXPECT_TRUE(has(m, "scene.yaml:6")) << m;
    EXPECT_TRUE(has(m, "particles.balls[1][0] = '" + bad +
                           "': centre coordinate of ball 1 is not a finite number"))
        << m;
  }
  const std::string v = read_error(scene("[0.005, 0.005, 0.005, 0.001, 0, .nan, 0]"));
  EXPECT_TRUE(has(v, "particles.balls[1][5] = '.nan': velocity of ball 1")) << v;
  const std::string r = read_error(scene("[0.005, 0.005, 0.005, .inf]"));
  EXPECT_TRUE(has(r, "particles.balls[1][3] = '.inf': radius of ball 1")) << r;
}

TEST(InputChecks, NonFiniteBoxCornerAndWallPointAreNamed) {
  std::string t = R"(particles:
  lo: [0, 0, 0]
  hi: [0.02, 0.02, .inf]
  generate: {n: 10, radius_min: 0.0008, radius_max: 0.001}
contact: {kn: 1.0e4}
run: {steps: 1}
)";
  const std::string m = read_error(t);
  EXPECT_TRUE(has(m, "scene.yaml:3")) << m;
  EXPECT_TRUE(has(m, "particles.hi = '.inf': not a finite number")) << m;
  std::string far_text = scene("[0.005, 0.005, 0.005, 0.001]");
  far_text.replace(far_text.find("lo: [0, 0, 0]"), 13, "lo: [-1e300, 0, 0]");
  const std::string far = read_error(far_text);
  EXPECT_TRUE(has(far, "particles.lo = '-1e+300': box corner too far from the origin")) << far;
  const std::string w = read_error(scene("[0.005, 0.005, 0.005, 0.001]",
                                         "walls:\n  - {point: [0, .nan, 0], normal: [0, 0, 1], "
                                         "kn: 1.0e4}\n"));
  EXPECT_TRUE(has(w, "walls[0].point = '.nan': not a finite number")) << w;
}

TEST(InputChecks, BallOutsideTheOpenBoxBeyondTheMarginIsNamed) {
  // Box edge 0.01 m, default escape_margin 1: x up to 0.02 m is accepted, 0.0201 m is not.
  EXPECT_EQ(read_error(scene("[0.0199, 0.005, 0.005, 0.001]")), "no error");
  const std::string m = read_error(scene("[0.0201, 0.005, 0.005, 0.001]"));
  EXPECT_TRUE(has(m, "ball 1: centre (0.0201, 0.005, 0.005) lies outside the box along x")) << m;
  EXPECT_TRUE(has(m, "x in [-0.01, 0.02]")) << m;
  std::string narrow = scene("[0.0201, 0.005, 0.005, 0.001]");
  narrow.replace(narrow.find("  lo:"), 0, "  escape_margin: 0.5\n");
  const std::string m2 = read_error(narrow);
  EXPECT_TRUE(has(m2, "x in [-0.005, 0.015]")) << m2;
}

TEST(InputChecks, NonFiniteFieldsOfAParticleCsvAreNamed) {
  const std::string csv = temp_path("balls.csv");
  const std::string yaml = temp_path("scene.yaml");
  std::ofstream(yaml) << "particles: {file: " << csv
                      << "}\ncontact: {kn: 1.0e4}\nrun: {steps: 1}\n";
  const std::string head = "# box 0 0.01 0 0.01 0 0.01\nid,x,y,z,radius,density,vx,vy,vz\n"
                           "0,0.002,0.005,0.005,0.001,2650,0,0,0\n";
  const std::pair<std::string, std::string> cases[] = {
      {"1,nan,0.005,0.005,0.001,2650,0,0,0", "x = 'nan': not a finite number"},
      {"1,0.005,-inf,0.005,0.001,2650,0,0,0", "y = '-inf': not a finite number"},
      {"1,0.005,0.005,0.005,0.001,2650,0,0,inf", "vz = 'inf': not a finite number"},
      {"1,0.005,0.005,0.005,0.001,2650,0,0,1e999", "vz = '1e999': not a number"},
      {"1.5,0.005,0.005,0.005,0.001,2650,0,0,0", "id = '1.5': not an integer id"}};
  for (const auto& [row, expect] : cases) {
    std::ofstream(csv) << head << row << "\n";
    try {
      (void)read_scene(*InputFile::load(yaml));
      ADD_FAILURE() << row << " accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(has(m, csv + ":4")) << m;
      EXPECT_TRUE(has(m, expect)) << m;
    }
  }
  std::ofstream(csv) << "# box 0 0.01 0 0.01 0 -0.01\nid,x,y,z,radius,density,vx,vy,vz\n";
  try {
    (void)read_scene(*InputFile::load(yaml));
    ADD_FAILURE() << "inverted box accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(has(e.what(), "zhi is not above zlo")) << e.what();
  }
  std::filesystem::remove(csv);
  std::filesystem::remove(yaml);
}

TEST(InputChecks, FixedTimeStepAboveTheCriticalOneIsRefused) {
  // Two free balls: the critical step is sqrt(m / kn), m = 2650 x 4/3 pi (1 mm)^3 (a ball
  // without contacts counts one contact of stiffness kn; no rotational stiffness).
  const double m = 2650.0 * 4.0 / 3.0 * std::numbers::pi * 1e-9;
  const double crit = std::sqrt(m / 1.0e4);
  auto with_dt = [&](double dt, const std::string& more = "") {
    return scene("[0.005, 0.005, 0.005, 0.001]",
                 fmt::format("time: {{dt: {:.17g}{}}}\n", dt, more));
  };
  Scene ok = read_scene(*InputFile::parse(with_dt(0.999 * crit), "scene.yaml"));
  EXPECT_NO_THROW(init_scene(ok));
  Scene bad = read_scene(*InputFile::parse(with_dt(1.001 * crit), "scene.yaml"));
  try {
    init_scene(bad);
    FAIL() << "dt above the critical step accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(has(msg, "scene.yaml:9: time.dt")) << msg;
    EXPECT_TRUE(has(msg, fmt::format("above the critical time step {:.4g} s", crit))) << msg;
  }
  // The explicit override is accepted and stated among the parameters of the record.
  Scene forced =
      read_scene(*InputFile::parse(with_dt(1e-3, ", allow_unstable_dt: true"), "scene.yaml"));
  EXPECT_NO_THROW(init_scene(forced));
  bool stated = false;
  for (const auto& v : forced.values)
    for (const auto& [k, val] : v.listing())
      stated = stated || (k == "time.allow_unstable_dt" && val == "true");
  EXPECT_TRUE(stated);
}

TEST(InputChecks, ABallLeavingTheOpenBoxStopsTheRunNamingIt) {
  // Ball 1 flies along +x at 50 m/s with nothing in its way: x_k = 0.005 + k x 50 dt exactly
  // (the same sum as the engine's), out of hi + margin x edge = 0.02 m from step `out` on. The
  // bounds are checked at rebuilds, and the flying ball triggers one every half skin (0.1 mm,
  // two or three steps), so the run stops within three steps of `out`, naming the ball where
  // it is then.
  Scene sc = read_scene(*InputFile::parse(
      scene("[0.005, 0.005, 0.005, 0.001, 50, 0, 0]", "time: {dt: 1.0e-6}\n"), "scene.yaml"));
  init_scene(sc);
  System& s = sc.system;
  std::vector<double> xk{0.005};
  while (xk.back() <= 0.02)
    xk.push_back(xk.back() + 1.0e-6 * 50);
  const long out = long(xk.size()) - 1;
  for (int k = 0; k < 3; ++k)
    xk.push_back(xk.back() + 1.0e-6 * 50);
  try {
    for (long k = 0; k < 1000; ++k)
      s.step();
    FAIL() << "the ball left the box unnoticed";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    const long at = s.step_count() + 1; // the step that threw
    EXPECT_GE(at, out);
    EXPECT_LE(at, out + 3);
    EXPECT_TRUE(has(m, fmt::format("ball 1 (index 1) left the domain in step {}", at))) << m;
    EXPECT_TRUE(has(m, fmt::format("position ({:.6g}, 0.005, 0.005), velocity (50, 0, 0) m/s",
                                   xk[std::size_t(at)])))
        << m;
    EXPECT_TRUE(has(m, "along x it must stay in [-0.01, 0.02] m")) << m;
  }
}

TEST(InputChecks, ANonFiniteStateStopsTheRunNamingStepBallAndQuantity) {
  System s;
  s.box = {{0, 0, 0}, {0.01, 0.01, 0.01}, {false, false, false}};
  s.balls.add(7, {0.002, 0.005, 0.005}, 0.001, 2650);
  s.balls.add(8, {0.006, 0.005, 0.005}, 0.001, 2650);
  s.set_contact_law({1.0e4, 0, 0, 0, 0});
  s.set_time_step(1e-6);
  s.set_skin(1e-4);
  s.init();
  for (int k = 0; k < 3; ++k)
    s.step();
  System spin = s;
  s.balls.v[1].y = std::nan("");
  try {
    s.step();
    FAIL() << "NaN velocity stepped on";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(has(m, "went non-finite in step 4")) << m;
    EXPECT_TRUE(has(m, "ball 8 (index 1) has velocity (0, nan, 0), position (0.006, nan, 0.005)"))
        << m;
  }
  spin.balls.w[0].z = std::numeric_limits<double>::infinity();
  try {
    spin.step();
    FAIL() << "infinite spin stepped on";
  } catch (const NumericalError& e) {
    EXPECT_TRUE(has(e.what(), "ball 7 (index 0) has spin (0, 0, inf)")) << e.what();
  }
}

TEST(InputChecks, NeighbourGridIsBoundedAndItsListExact) {
  // 300 balls in a 6 mm cube and a touching pair 10 km away along y and z: cells one cutoff
  // wide would number 7 x 1024 x 1024 over the span; the grid keeps at most 16 per ball + 4096
  // and the list stays the brute-force one.
  Box box{{0, 0, 0}, {6e-3, 6e-3, 6e-3}, {false, false, false}};
  Particles p = clastic::dem::testing::random_balls(300, box, 0.2e-3, 0.4e-3, 3);
  p.add(300, {3e-3, 1e4, 1e4}, 0.3e-3, 2500);
  p.add(301, {3e-3, 1e4, 1e4 + 0.5e-3}, 0.3e-3, 2500); // the far pair touches
  const double skin = 0.05e-3;
  NeighborSearch ns(skin);
  PairList pl;
  ns.build(p, box, pl);
  const Vec3 g = ns.grid();
  EXPECT_LE(g.x * g.y * g.z, 16.0 * 302 + 4096);
  std::set<std::pair<std::uint32_t, std::uint32_t>> ref, got;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double reach = p.r[i] + p.r[j] + skin;
      const Vec3 d = p.x[i] - p.x[j];
      if (dot(d, d) < reach * reach) ref.insert({i, j});
    }
  for (std::size_t q = 0; q < pl.size(); ++q)
    got.insert({pl.i[q], pl.j[q]});
  ASSERT_GT(ref.size(), 100u);
  EXPECT_TRUE(ref.count({300, 301}));
  EXPECT_EQ(got, ref);
}
