// Laboratory protocols on a small sample (test_lab_fixture.hpp: 27 grains of 13 balls):
// isotropic servo, wall stress against Love-Weber, stress paths, 1D compression with and
// without breakage, quasi-static loading.
#include "test_lab_fixture.hpp"

#include "clastic/dem/io/vtk.hpp"
#include "clastic/dem/lab/lab_input.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace clastic::dem {
namespace {

using testing::packed_sample;
using testing::small_control;

std::size_t axis_col(int wall) {
  return std::size_t(wall);
}

/// Mean wall stress of axis a at row r.
double axis_stress(const LabSeries& s, std::size_t r, int a) {
  return 0.5 * (s.sigma_wall[6 * r + axis_col(2 * a)] + s.sigma_wall[6 * r + axis_col(2 * a + 1)]);
}

TEST(LabIsotropic, ServoReachesThePressureAndHoldsInEquilibrium) {
  const auto& ps = packed_sample();
  EXPECT_EQ(ps.packing.stop_reason, "target");
  const std::size_t r = ps.series.rows() - 1;
  // The hold criterion: every axis within 1 % of 2 MPa, unbalanced force ratio below 0.01.
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(axis_stress(ps.series, r, a), 2e6, 0.01 * 2e6) << a;
  EXPECT_LT(ps.series["unbalanced"][r], 0.01);
  // The grid packed: the grains touch (coordination above the 12 bonds' contribution alone is
  // not asked; contacts between grains exist and e fell from the grid's value).
  EXPECT_GT(ps.series["n_contacts"][r], 27.0);
  EXPECT_LT(ps.series["e_macro"][r], ps.series["e_macro"][0]);
}

TEST(LabIsotropic, UnloadingToAnOcrTargetsTheLargestPressureOverIt) {
  Sample s = packed_sample().sample;
  LabReference ref = packed_sample().ref;
  LabSeries ser;
  Stage load = testing::isotropic_stage(4e6);
  const StageResult r1 = run_stage(s, load, 0, small_control(), ref, ser);
  ASSERT_EQ(r1.stop_reason, "target");
  const double pmax = ref.max_p;
  Stage un = testing::isotropic_stage(0);
  un.ocr = 2;
  const StageResult r2 = run_stage(s, un, 1, small_control(), ref, ser);
  ASSERT_EQ(r2.stop_reason, "target");
  // OCR 2 of the largest p seen (>= 4 MPa less the hold tolerance).
  EXPECT_GE(pmax, 0.99 * 4e6);
  EXPECT_NEAR(ser["p"].back(), pmax / 2, 0.01 * pmax / 2);
  // Unloading (at the loading's rate, 2e11 Pa/s) swells the sample, by less than the loading
  // compressed it (the rebound is elastic, the compression partly plastic), and breaks fewer
  // bonds than the loading did (paper: unloading paths crush almost nothing). Slower unloading
  // of this grid sample creeps instead (docs/lab-tests.md, limitations).
  const auto& ev = ser["eps_v"];
  const auto& nb = ser["bonds_broken"];
  const double d_load = ev[r1.last_row] - ev[r1.first_row];
  const double d_unload = ev[r2.last_row] - ev[r2.first_row];
  EXPECT_GT(d_load, 0.0);
  EXPECT_LT(d_unload, 0.0);
  EXPECT_LT(-d_unload, d_load);
  EXPECT_LE(nb[r2.last_row] - nb[r2.first_row], nb[r1.last_row] - nb[r1.first_row]);
}

TEST(LabMeasures, WallStressAgreesWithLoveWeberInEquilibrium) {
  const auto& ps = packed_sample();
  const std::size_t r = ps.series.rows() - 1;
  // Love-Weber over contacts, bonds and wall contacts equals the boundary average in static
  // equilibrium; what remains is the out-of-balance force (unbalanced < 0.01) and the kinetic
  // part: 2 % covers both.
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(ps.series.sigma[6 * r + std::size_t(a)], axis_stress(ps.series, r, a), 0.02 * 2e6)
        << "axis " << a;
  EXPECT_NEAR(ps.series["p_lw"][r], ps.series["p"][r], 0.02 * ps.series["p"][r]);
}

/// Perpendicular distance of the measured (p, q) from the straight path through (p0, q0) along
/// (dp, dq), largest over the rows after the first `skip`.
double path_error(const LabSeries& s, double dp, double dq, std::size_t skip = 0) {
  const double len = std::hypot(dp, dq);
  const double p0 = s["p"][0], q0 = s["q"][0];
  double worst = 0;
  for (std::size_t r = skip; r < s.rows(); ++r)
    worst = std::max(worst, std::abs((s["p"][r] - p0) * dq - (s["q"][r] - q0) * dp) / len);
  return worst;
}

TEST(LabProbe, StressControlFollowsTheStraightPath) {
  const auto& ps = packed_sample();
  Sample s = ps.sample;
  LabReference ref = ps.ref;
  LabSeries ser;
  Stage st;
  st.kind = StageKind::Probe;
  st.name = "k1";
  st.dp = 1;
  st.dq = 1;
  st.control = ProbeControl::Stress;
  st.rate = 1e11; // 1 MPa per 10 us of path length
  st.stop.q_max = 1.5e6;
  st.stop.max_steps = 100000;
  const StageResult r = run_stage(s, st, 0, small_control(), ref, ser);
  EXPECT_EQ(r.stop_reason, "q_max");
  // The servo lags along the path but keeps to it: within 5 % of the starting pressure (the
  // servo's error band at this rate; the walls' stresses fluctuate by a few 0.1 MPa).
  EXPECT_LT(path_error(ser, 1, 1), 0.05 * 2e6);
}

TEST(LabProbe, StrainControlHoldsConstantPressure) {
  const auto& ps = packed_sample();
  Sample s = ps.sample;
  LabReference ref = ps.ref;
  LabSeries ser;
  Stage st;
  st.kind = StageKind::Probe;
  st.name = "g";
  st.dp = 0;
  st.dq = 1;
  st.control = ProbeControl::Auto; // sigma_1 rises: strain control
  st.strain_rate = 100;
  st.stop.axial_strain = 0.002;
  st.stop.max_steps = 100000;
  const StageResult r = run_stage(s, st, 0, small_control(), ref, ser);
  EXPECT_EQ(r.stop_reason, "axial_strain");
  // q rose and p stayed within 5 % of its start (the lateral servo follows sigma_1 one step
  // behind).
  EXPECT_GT(ser["q"].back(), 0.3e6);
  EXPECT_LT(path_error(ser, 0, 1), 0.05 * 2e6);
}

/// 1D compression of a copy of the packed sample at 50 /s to a vertical stress of `sv` or an
/// axial strain of `max_strain`.
LabSeries oedometer(double bond_strength, double sv, double max_strain,
                    StageResult* res = nullptr) {
  const auto& ps = packed_sample(bond_strength);
  Sample s = ps.sample;
  LabReference ref = ps.ref;
  LabSeries ser;
  Stage st;
  st.kind = StageKind::Oedometer;
  st.name = "1d";
  st.strain_rate = 50;
  st.stop.sigma_1 = sv;
  st.stop.axial_strain = max_strain;
  st.stop.max_steps = 200000;
  const StageResult r = run_stage(s, st, 0, small_control(), ref, ser);
  if (res) *res = r;
  return ser;
}

/// The crushable sample to 20 MPa (shared by the tests below).
const LabSeries& crushable_1d(StageResult* res = nullptr) {
  static StageResult r;
  static const LabSeries s = oedometer(5.0, 20e6, 0.05, &r);
  if (res) *res = r;
  return s;
}

TEST(LabOedometer, LateralStrainZeroAndBreakageGrowsWithStress) {
  StageResult r;
  const LabSeries& s = crushable_1d(&r);
  ASSERT_TRUE(r.stop_reason == "sigma_1" || r.stop_reason == "axial_strain") << r.stop_reason;
  // Lateral walls fixed: eps_2 = eps_3 = 0 exactly; eps_v = eps_1.
  EXPECT_EQ(s["eps_2"].back(), 0.0);
  EXPECT_EQ(s["eps_3"].back(), 0.0);
  EXPECT_DOUBLE_EQ(s["eps_v"].back(), s["eps_1"].back());
  // K0 between 0 and 1 once loaded (a granular sample: lateral below vertical).
  EXPECT_GT(s["k0"].back(), 0.0);
  EXPECT_LT(s["k0"].back(), 1.0);
  // Breakage: bonds do not heal, so the column cannot fall; the test is that the record's
  // breakage is the engine's count of broken bonds at every row, that loading from 2 MPa to
  // sigma_v well above it breaks bonds, and that breakage rises with sigma_v (binned).
  const auto& b = s["breakage"];
  for (std::size_t k = 1; k < s.rows(); ++k)
    EXPECT_GE(b[k], b[k - 1]);
  EXPECT_GT(b.back(), b.front());
  std::size_t mid = 0;
  while (mid < s.rows() && s["sigma_1"][mid] < 0.5 * (s["sigma_1"][0] + s["sigma_1"].back()))
    ++mid;
  EXPECT_LT(b[mid], b.back());
}

TEST(LabOedometer, UnbreakableGrainsNeverBreakAndCarryMore) {
  // The packing is done with strong bonds (fixture), so the unbreakable sample (bonds of 1e6 N;
  // forces here stay below 20 N) starts from the bitwise same state as the crushable one;
  // loaded to the axial strain where the crushable one reached 20 MPa, it has broken nothing and
  // carries more.
  StageResult rc, ru;
  const LabSeries& c = crushable_1d(&rc);
  ASSERT_EQ(packed_sample(1e6).series.sigma_wall, packed_sample(5.0).series.sigma_wall);
  const double strain = c["eps_1"].back() - c["eps_1"].front();
  const LabSeries u = oedometer(1e6, 1e30, strain, &ru);
  ASSERT_EQ(ru.stop_reason, "axial_strain");
  EXPECT_EQ(u["bonds_broken"].back(), 0.0);
  EXPECT_GT(c["bonds_broken"].back(), 0.0);
  // The paper's 1D observation: crushing limits the wall forces.
  EXPECT_GT(u["sigma_1"].back(), c["sigma_1"].back());
}

TEST(LabOedometer, StaysQuasiStatic) {
  const LabSeries& s = crushable_1d();
  // Inertial number I = eps_dot D sqrt(rho / p) below 1e-3 (GDR MiDi 2004: quasi-static
  // regime) on every row once the sample carries 1 MPa.
  double worst = 0;
  for (std::size_t r = 0; r < s.rows(); ++r)
    if (s["p"][r] > 1e6) worst = std::max(worst, s["inertial_number"][r]);
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(worst, 1e-3);
}

} // namespace
} // namespace clastic::dem

namespace clastic::dem {
namespace {

TEST(LabSnapshots, OneSnapshotPerRowCadenceWithAnIndex) {
  const auto& ps = testing::packed_sample();
  Sample s = ps.sample;
  LabReference ref = ps.ref;
  LabControl ctl = testing::small_control();
  ctl.snapshot_every = 5;
  const auto dir = std::filesystem::temp_directory_path() / "clastic_lab_snapshots";
  std::filesystem::remove_all(dir);
  LabSnapshots snaps(dir.string(), "lab");
  ref.snapshots = &snaps;
  Stage st;
  st.kind = StageKind::Oedometer;
  st.stop.max_steps = 400; // 20 rows of 20 steps
  LabSeries ser;
  lab_measure(s, ref, 0, ser);
  (void)run_stage(s, st, 0, ctl, ref, ser);
  // Rows 0..20; a snapshot at rows 5, 10, 15, 20.
  EXPECT_EQ(ser.rows(), 21u);
  ASSERT_EQ(snaps.entries().size(), 4u);
  EXPECT_TRUE(std::filesystem::exists(snaps.pvd_path()));
  for (const auto& e : snaps.entries())
    EXPECT_TRUE(std::filesystem::exists(dir / e.file));
  std::filesystem::remove_all(dir);
}

} // namespace
} // namespace clastic::dem

namespace clastic::dem {
namespace {

TEST(LabSample, ASavedSampleLoadsAndStepsAsTheOriginal) {
  // The laboratory's starting states come from write_sample / read_sample (sample.hpp): a
  // sample saved and loaded gives the bitwise same 1D record as the one in memory.
  const auto& ps = testing::packed_sample();
  const auto path = std::filesystem::temp_directory_path() / "clastic_lab_sample.bin";
  write_sample(path.string(), ps.sample);
  Sample loaded = read_sample(path.string());
  std::filesystem::remove(path);
  Sample mem = ps.sample;
  Stage st;
  st.kind = StageKind::Oedometer;
  st.stop.max_steps = 600;
  LabSeries a, b;
  LabReference ra = ps.ref, rb = ps.ref;
  (void)run_stage(mem, st, 0, testing::small_control(), ra, a);
  (void)run_stage(loaded, st, 0, testing::small_control(), rb, b);
  ASSERT_EQ(a.rows(), b.rows());
  for (std::size_t c = 0; c < kLabColumns.size(); ++c)
    EXPECT_EQ(a.col[c], b.col[c]) << kLabColumns[c];
  EXPECT_EQ(a.sigma, b.sigma);
  EXPECT_EQ(loaded.n_grains, mem.n_grains);
  EXPECT_EQ(loaded.grain_diameter, mem.grain_diameter);
}

// A ball that escapes through a wall stops the run naming it (docs/input-checks.md): the lab's
// escape bounds are the walls' box widened by one box edge on every side, for a grid sample
// and a sample file alike.
TEST(LabSample, ABallBeyondTheWallsStopsTheRunNamingIt) {
  // The grid sample as built (no packing: the bounds do not depend on it, and the test stays
  // fast), once from its spec and once from a sample file.
  const auto path = std::filesystem::temp_directory_path() / "clastic_lab_escape.sample";
  write_sample(path.string(), grid_sample(testing::small_grid_spec(5.0), small_control().walls));
  LabSetup grid, file;
  grid.grid = testing::small_grid_spec(5.0);
  grid.control = file.control = testing::small_control();
  file.sample_file = path.string();
  for (LabSetup* setup : {&grid, &file}) {
    Sample s = lab_sample(*setup);
    const auto& w = s.system.walls;
    const Vec3 lo{w[XLo].point.x, w[YLo].point.y, w[ZLo].point.z};
    const Vec3 hi{w[XHi].point.x, w[YHi].point.y, w[ZHi].point.z};
    const auto [elo, ehi] = s.system.escape_bounds();
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(elo[a], lo[a] - (hi[a] - lo[a])) << a;
      EXPECT_EQ(ehi[a], hi[a] + (hi[a] - lo[a])) << a;
    }
    s.system.balls.x[5].y = ehi.y + 1e-9;
    try {
      s.system.step();
      ADD_FAILURE() << "a ball beyond the walls' bounds stepped on";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find(
                    fmt::format("ball {} (index 5) left the domain", s.system.balls.id[5])),
                std::string::npos)
          << e.what();
    }
  }
  std::filesystem::remove(path);
}

} // namespace
} // namespace clastic::dem
