// The element-test driver with MCC against the closed forms (closed_form.hpp), for both
// integrators. Tolerance: 1e-4 relative, as issue 2 asks, at "fine steps". The implicit return
// is first order in the increment: its error in q and eps_q was measured at about 19 d eps
// (undrained, d eps the axial strain increment) and 3.2 / n (drained, n increments to
// eta = 1.2), so the increments below (2e-6 in strain, n = 64000) leave a margin of 2 to 3; the
// explicit integrator is bounded by its STOL = 1e-8 instead. The volume is exact for both (the
// exponential elastic law and the hardening law integrate exactly), to about 1e-8. Stresses are
// compared relative to their own value, strains relative to the largest strain of the stage (a
// strain that starts at 0 has no scale of its own).
#include "clastic/constitutive/closed_form.hpp"
#include "clastic/constitutive/element_test.hpp"
#include "clastic/constitutive/element_test_io.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::constitutive;
using namespace clastic::constitutive::closed_form;

namespace {

MccParameters sand(Elasticity el = Elasticity::ConstantPoisson) {
  MccParameters m;
  m.M = 1.25;
  m.lambda = 0.2;
  m.kappa = 0.02;
  m.elasticity = el;
  m.nu = 0.25;
  m.G = 2e8;
  return m;
}

constexpr double p0 = 1e7; // 10 MPa
constexpr double e0 = 0.8;
constexpr double tol = 1e-4;
constexpr int fine = 64000; // increments of a drained stage (see above)

// Undrained (strain-controlled) stages: increments of 2e-6 over the first 3 % of axial strain,
// where the stress path bends, 7e-6 while eta still moves (on the dry side, OCR 4, eta - M is
// still 0.03 at eps_q = 3 %), then coarser ones out to the critical state.
std::vector<Stage> undrained_to(double eps_a) {
  return {undrained_triaxial_stage(Target::EpsA, 0.03, 15000),
          undrained_triaxial_stage(Target::EpsA, 0.07, 10000),
          undrained_triaxial_stage(Target::EpsA, eps_a - 0.1, 1000)};
}

struct Trace {
  ElementTestResult r;
  std::vector<double> p, q, eps_v, eps_q, eps_a, u, v, pc;
};

Trace run(const MccParameters& m, Integrator integ, double ocr, std::vector<Stage> stages,
          const MaterialState* start = nullptr) {
  StepOptions opt;
  opt.integrator = integ;
  const MaterialState s0 = start ? *start : mcc_isotropic_state(m, p0, ocr, e0);
  Trace out;
  out.r = run_element_test(mcc_step_function(m, opt), s0, stages, DriverOptions{}, nullptr, {"pc"});
  const auto col = [&](const char* n) { return element_test_series(out.r, n); };
  out.p = col("p");
  out.q = col("q");
  out.eps_v = col("eps_v");
  out.eps_q = col("eps_q");
  out.eps_a = col("eps_a");
  out.u = col("u");
  out.v = col("v");
  out.pc = col("pc");
  return out;
}

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}
double max_abs(const std::vector<double>& x) {
  double m = 0;
  for (double v : x)
    m = std::max(m, std::abs(v));
  return m;
}

std::string describe(const ElementTestResult& r) {
  std::string s;
  for (const auto& st : r.stages)
    s += st.name + ": " + st.goal + " " + st.message + "\n";
  return s;
}

class Driver : public ::testing::TestWithParam<Integrator> {};

std::string integrator_name(const ::testing::TestParamInfo<Integrator>& i) {
  return i.param == Integrator::Implicit ? "implicit" : "explicit";
}

} // namespace

// --- undrained triaxial compression, isotropic OCR 1, 1.5 and 4 --------------------------------

class DriverUndrained : public ::testing::TestWithParam<std::tuple<Integrator, double>> {};

TEST_P(DriverUndrained, StressPathPorePressureAndStrengthMatchClosedForm) {
  const auto [integ, ocr] = GetParam();
  const MccParameters m = sand();
  // Strain-controlled to eps_a = 0.25, where eta is within 1e-9 of M (the approach is
  // exponential in eps_q with scale kappa L / (v M) = 0.008), so the end state is p'_f, s_u.
  const Trace r = run(m, integ, ocr, undrained_to(0.25));
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  const UndrainedTriaxial ref(m, p0, ocr * p0, 1 + e0);
  double err_p = 0, err_q = 0, err_u = 0;
  for (std::size_t i = 1; i < r.p.size(); ++i) {
    EXPECT_NEAR(r.eps_v[i], 0.0, 1e-12);
    EXPECT_NEAR(r.eps_q[i], r.eps_a[i], 1e-12); // undrained: eps_q = eps_a
    const PathPoint c = ref.at_eps_q(r.eps_q[i]);
    err_p = std::max(err_p, rel(r.p[i], c.p));
    err_q = std::max(err_q, rel(r.q[i], c.q));
    err_u = std::max(err_u, std::abs(r.u[i] - c.u) / ref.q_failure());
  }
  EXPECT_LT(err_p, tol) << "stress path p'";
  EXPECT_LT(err_q, tol) << "stress path q (shear strain)";
  EXPECT_LT(err_u, tol) << "excess pore pressure (relative to q_f)";
  EXPECT_LT(rel(r.p.back(), ref.p_failure()), tol) << "p'_f";
  EXPECT_LT(rel(0.5 * r.q.back(), ref.su()), tol) << "s_u";
  EXPECT_LT(std::abs(r.u.back() - (p0 + ref.q_failure() / 3 - ref.p_failure())) / ref.q_failure(),
            tol)
      << "u_f";
}

INSTANTIATE_TEST_SUITE_P(
    Both, DriverUndrained,
    ::testing::Combine(::testing::Values(Integrator::Implicit, Integrator::Explicit),
                       ::testing::Values(1.0, 1.5, 4.0)),
    [](const auto& i) {
      const double ocr = std::get<1>(i.param);
      return std::string(std::get<0>(i.param) == Integrator::Implicit ? "implicit" : "explicit") +
             "_ocr" +
             (ocr == 1     ? "1"
              : ocr == 1.5 ? "1_5"
                           : "4");
    });

// --- straight drained paths: constant cell pressure, constant p, dq/dp = 1.5 -------------------

namespace {

// Strains along a drained stress-controlled run against DrainedStressPath at the run's own p,q.
void expect_drained_path(const Trace& r, const DrainedStressPath& ref, bool by_q) {
  double err_v = 0, err_q = 0;
  const double scale_v = max_abs(r.eps_v), scale_q = max_abs(r.eps_q);
  for (std::size_t i = 1; i < r.p.size(); ++i) {
    const double t = by_q ? ref.t_at_q(r.q[i]) : ref.t_at_p(r.p[i]);
    const PathPoint c = ref.at(std::max(0.0, t));
    err_v = std::max(err_v, std::abs(r.eps_v[i] - c.eps_v) / scale_v);
    if (scale_q > 0) err_q = std::max(err_q, std::abs(r.eps_q[i] - c.eps_q) / scale_q);
    EXPECT_LT(rel(r.v[i], c.v), 1e-6);
  }
  EXPECT_LT(err_v, tol) << "eps_v";
  EXPECT_LT(err_q, tol) << "eps_q";
}

} // namespace

TEST_P(Driver, DrainedTriaxialCompressionAtConstantCellPressure) {
  // From OCR 1.5: elastic, then hardening to eta = 1.2 (M = 1.25), stress-controlled in q.
  const MccParameters m = sand();
  const double ocr = 1.5;
  const DrainedStressPath ref(m, p0, 0, ocr * p0, 1 + e0, 1, 3);
  const double q_end = 3 * ref.t_at_eta(1.2);
  const Trace r = run(m, GetParam(), ocr, {drained_triaxial_stage(Target::Q, q_end, fine)});
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  for (std::size_t i = 0; i < r.p.size(); ++i)
    EXPECT_NEAR(r.p[i] - r.q[i] / 3, p0, 1e-6 * p0);
  expect_drained_path(r, ref, true);
}

TEST_P(Driver, DrainedTriaxialStrainControlledReachesTheSameCurve) {
  // The same path driven by axial strain (mixed control: lateral stresses held, eps_a
  // prescribed) from normal consolidation, compared at the run's own q.
  const MccParameters m = sand(Elasticity::ConstantShear);
  const DrainedStressPath ref(m, p0, 0, p0, 1 + e0, 1, 3);
  const Trace r = run(m, GetParam(), 1.0, {drained_triaxial_stage(Target::EpsA, 0.15, fine)});
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  EXPECT_GT(r.q.back() / r.p.back(), 0.9); // well past yield, approaching eta = M = 1.25
  expect_drained_path(r, ref, true);
}

TEST_P(Driver, ConstantMeanStress) {
  const MccParameters m = sand();
  const DrainedStressPath ref(m, p0, 0, p0, 1 + e0, 0, 1);
  const Trace r = run(m, GetParam(), 1.0, {constant_p_stage(Target::Eta, 1.15, fine)});
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  for (double p : r.p)
    EXPECT_NEAR(p, p0, 1e-7 * p0);
  expect_drained_path(r, ref, true);
}

TEST_P(Driver, StressPathSlopeOnePointFive) {
  const MccParameters m = sand();
  const double ocr = 1.5;
  const DrainedStressPath ref(m, p0, 0, ocr * p0, 1 + e0, 1, 1.5);
  const double q_end = 1.5 * ref.t_at_eta(1.15);
  const Trace r = run(m, GetParam(), ocr, {stress_path_stage(1.5, Target::Q, q_end, fine)});
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  expect_drained_path(r, ref, true);
}

// --- isotropic: normal compression and unload-reload slopes ------------------------------------

TEST_P(Driver, NormalCompressionAndSwellingLines) {
  const MccParameters m = sand();
  const Trace r =
      run(m, GetParam(), 1.0,
          {isotropic_stage(Target::P, 4 * p0, 400), isotropic_stage(Target::P, p0, 400),
           isotropic_stage(Target::P, 4 * p0, 400), isotropic_stage(Target::P, 8 * p0, 400)});
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  const double v0 = 1 + e0;
  const double v_4 = v0 - m.lambda * std::log(4.0);  // NCL
  const double v_1 = v_4 + m.kappa * std::log(4.0);  // swelling line
  const double v_8 = v_4 - m.lambda * std::log(2.0); // back on the NCL after reloading
  const auto at_stage_end = [&](int k) {
    const auto& st = r.r.stages[std::size_t(k)];
    return std::size_t(st.first_step + st.n_steps - 1);
  };
  // v is compared on its change from v0 (the slopes), relative.
  EXPECT_LT(std::abs(r.v[at_stage_end(0)] - v_4) / (v0 - v_4), tol) << "NCL slope lambda";
  EXPECT_LT(std::abs(r.v[at_stage_end(1)] - v_1) / (v_1 - v_4), tol) << "unloading slope kappa";
  EXPECT_LT(std::abs(r.v[at_stage_end(2)] - v_4) / (v_1 - v_4), tol) << "reloading slope kappa";
  EXPECT_LT(std::abs(r.v[at_stage_end(3)] - v_8) / (v0 - v_8), tol) << "NCL again";
  EXPECT_LT(rel(r.pc[at_stage_end(1)], 4 * p0), tol) << "pc kept on unloading";
  for (double q : r.q)
    EXPECT_NEAR(q, 0.0, 1e-9 * p0);
}

// --- K0 of normal compression ------------------------------------------------------------------

TEST_P(Driver, OedometricNormalCompressionKeepsMccK0) {
  // Started on the K0 line (eta_K0, on the yield surface), oedometric loading to 10 p must keep
  // eta = eta_K0 (the solution is self-similar for constant nu) and follow v - ln p with slope
  // lambda (pc grows in proportion to p).
  const MccParameters m = sand();
  const K0Solution k0 = k0_normal_compression(m);
  Vec6 s = Vec6::Zero();
  s[0] = p0 * (1 + 2 * k0.eta / 3);
  s[1] = s[2] = p0 * (1 - k0.eta / 3);
  const double pc = p0 * (1 + k0.eta * k0.eta / (m.M * m.M));
  const MaterialState start = mcc_state_from_stress(m, s, pc, 1 + e0);
  const Trace r = run(m, GetParam(), 1.0, {oedometric_stage(Target::P, 10 * p0, 2000)}, &start);
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  const auto k0col = element_test_series(r.r, "k0");
  double err_eta = 0;
  for (std::size_t i = 1; i < r.p.size(); ++i) {
    err_eta = std::max(err_eta, rel(r.q[i] / r.p[i], k0.eta));
    EXPECT_NEAR(r.eps_v[i], r.eps_a[i], 1e-12); // no lateral strain
  }
  EXPECT_LT(err_eta, tol) << "eta_K0 = " << k0.eta;
  EXPECT_LT(rel(k0col.back(), k0.k0), tol);
  const double v_end = 1 + e0 - m.lambda * std::log(10.0);
  EXPECT_LT(std::abs(r.v.back() - v_end) / (1 + e0 - v_end), tol);
}

// --- full-tensor mode ---------------------------------------------------------------------------

TEST_P(Driver, RotatedUndrainedTriaxialInFullTensorModeMatchesClosedForm) {
  // The undrained triaxial strain path diag(1, -1/2, -1/2) eps_a, rotated by a general rotation
  // and prescribed as six strain components (engineering shear): invariants must follow the
  // closed form of the unrotated test (isotropy of MCC, tensor mode of the driver).
  const MccParameters m = sand();
  const double ocr = 1.5, ea = 0.1;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d E = R * Eigen::Vector3d(1, -0.5, -0.5).asDiagonal() * R.transpose() * ea;
  const std::vector<double> change = {E(0, 0),     E(1, 1),     E(2, 2),
                                      2 * E(1, 2), 2 * E(0, 2), 2 * E(0, 1)};
  std::vector<double> first(6), rest(6); // as undrained_to(): fine where the path bends
  for (int i = 0; i < 6; ++i) {
    first[i] = 0.3 * change[i];
    rest[i] = 0.7 * change[i];
  }
  const std::vector<bool> strain(6, false);
  const Trace r =
      run(m, GetParam(), ocr, {mixed_stage(strain, first, 15000), mixed_stage(strain, rest, 1000)});
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  const UndrainedTriaxial ref(m, p0, ocr * p0, 1 + e0);
  double err = 0;
  for (std::size_t i = 1; i < r.p.size(); ++i) {
    const PathPoint c = ref.at_eps_q(std::abs(r.eps_q[i])); // unsigned in tensor mode
    err = std::max({err, rel(r.p[i], c.p), rel(std::abs(r.q[i]), c.q)});
  }
  EXPECT_LT(err, tol);
}

TEST_P(Driver, ConstantHeightSimpleShearFollowsTheUndrainedPath) {
  // Simple shear at constant height has no volume change, so MCC's p-q path is the undrained
  // one, q = q(p) of the closed form, whatever the shear direction; it ends at p'_f.
  const MccParameters m = sand();
  const double ocr = 1.0;
  const Trace r = run(m, GetParam(), ocr, {simple_shear_stage(0.6, false, 6000)});
  ASSERT_TRUE(r.r.completed()) << describe(r.r);
  const UndrainedTriaxial ref(m, p0, ocr * p0, 1 + e0);
  double err = 0;
  for (std::size_t i = 1; i < r.p.size(); ++i) {
    EXPECT_NEAR(r.eps_v[i], 0.0, 1e-12);
    err = std::max(err, rel(r.q[i], ref.q_at_p(r.p[i])));
  }
  EXPECT_LT(err, tol);
  EXPECT_LT(rel(r.p.back(), ref.p_failure()), tol);
}

TEST_P(Driver, MixedPrincipalControlEqualsTheNamedStage) {
  // [strain, stress, stress] with the lateral stresses held is the drained triaxial stage: the
  // same six conditions, so the same result to round-off.
  const MccParameters m = sand();
  const Trace a = run(m, GetParam(), 1.2, {drained_triaxial_stage(Target::EpsA, 0.05, 200)});
  const Trace b = run(m, GetParam(), 1.2, {mixed_stage({false, true, true}, {0.05, 0, 0}, 200)});
  ASSERT_TRUE(a.r.completed() && b.r.completed());
  ASSERT_EQ(a.p.size(), b.p.size());
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    EXPECT_NEAR(a.q[i], b.q[i], 1e-9 * p0);
    EXPECT_NEAR(a.eps_v[i], b.eps_v[i], 1e-12);
  }
}

// --- stress control at the critical state ------------------------------------------------------

TEST_P(Driver, StressControlledApproachToCriticalStateStopsWithAClearStatus) {
  // q beyond the drained failure deviator cannot be carried: the stage must stop (Stalled), not
  // diverge, close to the critical state, with every recorded value finite.
  const MccParameters m = sand();
  const DrainedStressPath ref(m, p0, 0, p0, 1 + e0, 1, 3);
  const double q_cs = 3 * ref.t_critical();
  const Trace r = run(
      m, GetParam(), 1.0,
      {drained_triaxial_stage(Target::Q, 1.2 * q_cs, 100), isotropic_stage(Target::P, 2 * p0, 10)});
  ASSERT_EQ(r.r.stages.size(), 1u) << "later stages are not run";
  const StageReport& st = r.r.stages[0];
  EXPECT_EQ(st.status, StageStatus::Stalled);
  EXPECT_NE(st.message.find("critical state"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("until: eps_a"), std::string::npos) << st.message;
  EXPECT_FALSE(r.r.completed());
  for (std::size_t i = 0; i < r.p.size(); ++i) {
    ASSERT_TRUE(std::isfinite(r.p[i]) && std::isfinite(r.q[i]) && std::isfinite(r.eps_q[i]));
  }
  EXPECT_GT(r.q.back(), 0.99 * q_cs);
  EXPECT_LE(r.q.back(), q_cs * (1 + 1e-6));
  EXPECT_LT(r.q.back() / r.p.back(), m.M * (1 + 1e-6));
}

TEST_P(Driver, UndrainedStressControlBeyondStrengthStalls) {
  const MccParameters m = sand();
  const UndrainedTriaxial ref(m, p0, p0, 1 + e0);
  const Trace r =
      run(m, GetParam(), 1.0, {undrained_triaxial_stage(Target::Q, 1.1 * ref.q_failure(), 100)});
  ASSERT_EQ(r.r.stages.size(), 1u);
  EXPECT_EQ(r.r.stages[0].status, StageStatus::Stalled) << r.r.stages[0].message;
  EXPECT_GT(r.q.back(), 0.99 * ref.q_failure());
  EXPECT_LT(r.q.back(), ref.q_failure() * (1 + 1e-4));
}

INSTANTIATE_TEST_SUITE_P(Both, Driver,
                         ::testing::Values(Integrator::Implicit, Integrator::Explicit),
                         integrator_name);
