// Yield surfaces from breakage contours against independent truths: contour points placed on
// known ellipses by bisection (not by the library's closed form) along the seed paper's probe
// directions a..h from its branch point (20 MPa, 0), with and without noise; crossings of
// hand-built probes computed by hand.
#include "clastic/calibration/contours.hpp"

#include "clastic/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace clastic;
using namespace clastic::calibration;

namespace {

constexpr double kP0 = 20e6; // the fan's branch point (p, q) = (20 MPa, 0)

/// Probes a..h of docs/soil-paper.md, (dp, dq) as in its table.
const std::vector<std::pair<double, double>>& paper_directions() {
  static const std::vector<std::pair<double, double>> d{{1, 0}, {1, 0.5}, {1, 1}, {1, 1.5},
                                                        {1, 2}, {1, 3},   {0, 1}, {-1, 1}};
  return d;
}

/// Where the ray from (kP0, q0) along (dp, dq) (unit) leaves q^2 = M^2 p (pc - p), by bisection.
double bisected_length(double M, double pc, double dp, double dq, double q0 = 0) {
  const auto outside = [&](double t) {
    const double p = kP0 + t * dp, q = q0 + t * dq;
    return p <= 0 || q * q > M * M * p * (pc - p);
  };
  double lo = 0, hi = 1e6;
  while (!outside(hi))
    hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 0; ++i) {
    const double mid = 0.5 * (lo + hi);
    (outside(mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Contour points of the ellipse (M, pc) on the rays a..h, path length i times (1 + eps[i])
/// (no eps: on the ellipse).
std::vector<ContourPoint> ellipse_points(double M, double pc, double level,
                                         const std::vector<double>& eps = {}) {
  std::vector<ContourPoint> pts;
  for (auto [dp, dq] : paper_directions()) {
    const double len = std::hypot(dp, dq);
    ContourPoint c;
    c.level = level;
    c.p0 = kP0;
    c.dp = dp / len;
    c.dq = dq / len;
    c.t = bisected_length(M, pc, c.dp, c.dq) * (1 + (eps.empty() ? 0.0 : eps[pts.size()]));
    c.p = c.p0 + c.t * c.dp;
    c.q = c.t * c.dq;
    pts.push_back(c);
  }
  return pts;
}

/// Relative errors of the eight path lengths: normal, standard deviation `sigma`.
std::vector<double> noise(std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> normal(0, sigma);
  std::vector<double> eps(paper_directions().size());
  for (double& e : eps)
    e = normal(rng);
  return eps;
}

double sum_squares(double M, double pc, const std::vector<ContourPoint>& pts) {
  double ss = 0;
  for (const ContourPoint& c : pts) {
    const double r = bisected_length(M, pc, c.dp, c.dq) - c.t;
    ss += r * r;
  }
  return ss;
}

/// A probe with explicit rows.
Path probe(const std::string& name, std::vector<double> p, std::vector<double> q,
           std::vector<double> breakage) {
  Path path;
  path.name = name;
  path.control = Control::ProbeStress;
  path.rows.p = std::move(p);
  path.rows.q = std::move(q);
  path.rows.breakage = std::move(breakage);
  return path;
}

/// Probes a..h through a breakage field whose contours are the Cam Clay ellipses (M, pc(level)):
/// further breakage, of the bonds intact at the start (B0), g = (pc_M(p, q) - 40 MPa) / 200 MPa
/// (0 below 40 MPa) with pc_M(p, q) = p + q^2 / (M^2 p) the ellipse of this M through (p, q);
/// the level g is the ellipse pc = 40 MPa + g 200 MPa. `extent`: path length of each probe in
/// units of its distance to the ellipse of level `reach`.
std::vector<Path> field_probes(double M, double b0, double reach, double extent, int rows) {
  std::vector<Path> out;
  for (auto [dp, dq] : paper_directions()) {
    const double len = std::hypot(dp, dq);
    const double end = extent * bisected_length(M, 40e6 + reach * 200e6, dp / len, dq / len);
    std::vector<double> p, q, b;
    for (int k = 0; k <= rows; ++k) {
      const double t = end * k / rows;
      p.push_back(kP0 + t * dp / len);
      q.push_back(t * dq / len);
      const double pc = p.back() + q.back() * q.back() / (M * M * p.back());
      b.push_back(b0 + (1 - b0) * std::max(0.0, (pc - 40e6) / 200e6));
    }
    out.push_back(probe(std::string(1, char('a' + out.size())), p, q, b));
  }
  return out;
}

} // namespace

TEST(Contours, RayLengthIsTheBisectedCrossingFromAnyBranchPoint) {
  for (const double M : {0.6, 1.0, 1.4})
    for (const double pc : {25e6, 45e6, 90e6})
      for (auto [dp, dq] : paper_directions()) {
        const double len = std::hypot(dp, dq);
        const double t = bisected_length(M, pc, dp / len, dq / len);
        EXPECT_NEAR(ray_length(M, pc, kP0, 0, dp / len, dq / len), t, 1e-9 * t);
      }
  // A branch point off the p axis, (20, 8) MPa: ray lengths, and the fit through its rays.
  std::vector<ContourPoint> pts;
  for (auto [dp, dq] : paper_directions()) {
    const double len = std::hypot(dp, dq);
    ContourPoint c;
    c.p0 = kP0;
    c.q0 = 8e6;
    c.dp = dp / len;
    c.dq = dq / len;
    c.t = bisected_length(0.9, 45e6, c.dp, c.dq, c.q0);
    EXPECT_NEAR(ray_length(0.9, 45e6, c.p0, c.q0, c.dp, c.dq), c.t, 1e-9 * c.t);
    c.p = c.p0 + c.t * c.dp;
    c.q = c.q0 + c.t * c.dq;
    pts.push_back(c);
  }
  const EllipseFit f = fit_rays({pts});
  EXPECT_NEAR(f.M.value, 0.9, 1e-8);
  EXPECT_NEAR(f.pc[0].value, 45e6, 1e-8 * 45e6);
  EXPECT_TRUE(std::isnan(ray_length(1.0, 15e6, kP0, 0, 1, 0))); // start outside the ellipse
}

TEST(Contours, NoiseFreePointsGiveTheEllipseBack) {
  for (const double M : {0.75, 1.05})
    for (const double pc : {42e6, 52e6}) {
      const EllipseFit f = fit_rays({ellipse_points(M, pc, 0.02)});
      EXPECT_NEAR(f.M.value, M, 1e-8 * M);
      EXPECT_NEAR(f.pc[0].value, pc, 1e-8 * pc);
      EXPECT_EQ(f.n_points, 8u);
      const AlgebraicFit a = fit_algebraic(ellipse_points(M, pc, 0.02));
      ASSERT_TRUE(a.valid);
      EXPECT_NEAR(a.M, M, 1e-8 * M);
      EXPECT_NEAR(a.pc, pc, 1e-8 * pc);
    }
  // Three levels with one M: the shared fit returns M and each pc.
  std::vector<std::vector<ContourPoint>> levels;
  const std::vector<double> pcs{42e6, 46e6, 51e6};
  for (std::size_t l = 0; l < pcs.size(); ++l)
    levels.push_back(ellipse_points(0.9, pcs[l], 0.01 * double(l + 1)));
  const EllipseFit f = fit_rays(levels);
  EXPECT_NEAR(f.M.value, 0.9, 1e-8);
  for (std::size_t l = 0; l < pcs.size(); ++l)
    EXPECT_NEAR(f.pc[l].value, pcs[l], 1e-8 * pcs[l]);
}

TEST(Contours, NoisyFitIsTheLeastSquaresAlongTheRays) {
  std::mt19937_64 rng(7);
  const auto pts = ellipse_points(0.9, 45e6, 0.02, noise(rng, 0.01));
  const EllipseFit f = fit_rays({pts});
  const double ss = sum_squares(f.M.value, f.pc[0].value, pts);
  EXPECT_NEAR(f.sum_squares, ss, 1e-6 * ss);
  for (const double h : {-1e-4, 1e-4}) { // every nearby (M, pc) is worse
    EXPECT_GT(sum_squares(f.M.value * (1 + h), f.pc[0].value, pts), ss);
    EXPECT_GT(sum_squares(f.M.value, f.pc[0].value * (1 + h), pts), ss);
  }
  EXPECT_NEAR(f.residual_variance, ss / 6, 1e-6 * ss);
  EXPECT_GT(f.M.upper, f.M.value);
  EXPECT_LT(f.pc[0].lower, f.pc[0].value);
}

TEST(Contours, FitsWhereTheAlgebraicFitGivesNoEllipse) {
  // Four probes (a..d) at 30 % scatter: the first set whose algebraic fit has no ellipse.
  std::vector<ContourPoint> pts;
  for (unsigned s = 0; s < 100 && (pts.empty() || fit_algebraic(pts).valid); ++s) {
    std::mt19937_64 rng(s);
    pts = ellipse_points(0.9, 45e6, 0.02, noise(rng, 0.3));
    pts.resize(4);
  }
  ASSERT_FALSE(fit_algebraic(pts).valid);
  const EllipseFit f = fit_rays({pts}); // from the enclosing start alone
  const double ss = sum_squares(f.M.value, f.pc[0].value, pts);
  for (const double h : {-1e-4, 1e-4}) {
    EXPECT_GT(sum_squares(f.M.value * (1 + h), f.pc[0].value, pts), ss);
    EXPECT_GT(sum_squares(f.M.value, f.pc[0].value * (1 + h), pts), ss);
  }
}

TEST(Contours, UnitsAndScaleDoNotMoveTheFit) {
  std::mt19937_64 rng(11);
  const auto pa = ellipse_points(0.9, 45e6, 0.02, noise(rng, 0.01));
  auto mpa = pa;
  for (ContourPoint& c : mpa)
    for (double* v : {&c.p, &c.q, &c.p0, &c.q0, &c.t})
      *v *= 1e-6;
  const EllipseFit f = fit_rays({pa});
  const EllipseFit g = fit_rays({mpa});
  ContourOptions scaled;
  scaled.scale = 1e6;
  const EllipseFit h = fit_rays({pa}, scaled);
  EXPECT_NEAR(g.M.value, f.M.value, 1e-9);
  EXPECT_NEAR(g.pc[0].value * 1e6, f.pc[0].value, 1e-9 * f.pc[0].value);
  EXPECT_NEAR(g.M.standard_error, f.M.standard_error, 1e-6 * f.M.standard_error);
  EXPECT_NEAR(h.M.value, f.M.value, 1e-9);
  EXPECT_NEAR(h.pc[0].upper, f.pc[0].upper, 1e-9 * f.pc[0].upper);
  EXPECT_NEAR(h.residual_variance * 1e12, f.residual_variance, 1e-6 * f.residual_variance);
  EXPECT_NEAR(h.covariance[0][1], f.covariance[0][1], 1e-6 * std::abs(f.covariance[0][1]));
}

TEST(Contours, OnePercentNoiseUnbiasedWithCoveringIntervals) {
  const double M = 0.9, pc = 45e6;
  const int seeds = 200;
  double bias_M = 0, bias_pc = 0, rms_M = 0;
  int cover_M = 0, cover_pc = 0;
  for (int s = 0; s < seeds; ++s) {
    std::mt19937_64 rng(1000 + s);
    const auto pts = ellipse_points(M, pc, 0.02, noise(rng, 0.01));
    const EllipseFit f = fit_rays({pts});
    bias_M += (f.M.value / M - 1) / seeds;
    bias_pc += (f.pc[0].value / pc - 1) / seeds;
    rms_M += std::pow(f.M.value / M - 1, 2) / seeds;
    cover_M += f.M.lower <= M && M <= f.M.upper;
    cover_pc += f.pc[0].lower <= pc && pc <= f.pc[0].upper;
  }
  std::printf("ray fit: bias M %.4f %%, pc %.4f %%, rms M %.3f %%, coverage M %d, pc %d of %d\n",
              100 * bias_M, 100 * bias_pc, 100 * std::sqrt(rms_M), cover_M, cover_pc, seeds);
  EXPECT_LT(std::abs(bias_M), 0.005);
  EXPECT_LT(std::abs(bias_pc), 0.005);
  EXPECT_GE(cover_M, 0.90 * seeds);
  EXPECT_LE(cover_M, 0.99 * seeds);
  EXPECT_GE(cover_pc, 0.90 * seeds);
  EXPECT_LE(cover_pc, 0.99 * seeds);
}

TEST(Contours, AlgebraicFitIsMoreBiasedThanTheRayFit) {
  // Antithetic pairs (eps, -eps) cancel the estimates' first-order noise, leaving the bias.
  const double M = 0.9, pc = 45e6;
  const int pairs = 200;
  double ray_M = 0, ray_pc = 0, alg_M = 0, alg_pc = 0;
  for (int s = 0; s < pairs; ++s) {
    std::mt19937_64 rng(5000 + s);
    std::vector<double> eps = noise(rng, 0.01);
    for (int sign : {1, -1}) {
      for (double& e : eps)
        e *= sign;
      const auto pts = ellipse_points(M, pc, 0.02, eps);
      const EllipseFit f = fit_rays({pts});
      const AlgebraicFit a = fit_algebraic(pts);
      ASSERT_TRUE(a.valid);
      ray_M += (f.M.value / M - 1) / (2 * pairs);
      ray_pc += (f.pc[0].value / pc - 1) / (2 * pairs);
      alg_M += (a.M / M - 1) / (2 * pairs);
      alg_pc += (a.pc / pc - 1) / (2 * pairs);
    }
  }
  std::printf(
      "1 %% noise, bias: ray fit M %+.4f %%, pc %+.4f %%; algebraic M %+.4f %%, pc %+.4f %%\n",
      100 * ray_M, 100 * ray_pc, 100 * alg_M, 100 * alg_pc);
  EXPECT_GT(std::abs(alg_M), 3 * std::abs(ray_M));
  EXPECT_GT(std::abs(alg_pc), 3 * std::abs(ray_pc));
}

namespace {

/// How often AICc (first) and AIC (second) prefer the shared M over `seeds` noisy sets of
/// three levels (1 % noise); `rejected`: how often the F test rejects the shared M at 5 %.
std::pair<int, int> shared_preferred(const std::vector<double>& Ms, const std::vector<double>& pcs,
                                     int seeds, int& rejected) {
  std::pair<int, int> shared{0, 0};
  for (int s = 0; s < seeds; ++s) {
    std::mt19937_64 rng(9000 + s);
    std::vector<std::vector<ContourPoint>> levels;
    for (std::size_t l = 0; l < Ms.size(); ++l)
      levels.push_back(ellipse_points(Ms[l], pcs[l], 0.01 * double(l + 1), noise(rng, 0.01)));
    const ContourComparison c = compare_levels(levels);
    shared.first += c.shared_preferred;
    shared.second += c.aic_shared <= c.aic_separate;
    rejected += c.p_value_f < 0.05;
  }
  return shared;
}

} // namespace

TEST(Contours, AicPrefersASharedMOnlyWhenTheLevelsShareOne) {
  const int seeds = 100;
  int reject_one = 0, reject_three = 0;
  const auto one_M = shared_preferred({0.9, 0.9, 0.9}, {42e6, 46e6, 51e6}, seeds, reject_one);
  // The paper's fitted contours (docs/soil-paper.md, of intact: 0.8, 2 and 5 %).
  const auto three_M =
      shared_preferred({0.73, 0.88, 1.06}, {42.4e6, 41.9e6, 45e6}, seeds, reject_three);
  std::printf("shared M preferred by AICc (AIC) in %d (%d) of %d sets from one M, %d (%d) from "
              "three\n",
              one_M.first, one_M.second, seeds, three_M.first, three_M.second);
  EXPECT_GE(one_M.first, 0.85 * seeds); // measured over 5000 sets: 93.5 % (AIC: 77.5 %)
  EXPECT_EQ(three_M.first, 0);
  std::printf("the F test rejects it at 5 %% in %d and %d of %d\n", reject_one, reject_three,
              seeds);
  EXPECT_LE(reject_one, 0.15 * seeds); // measured over 5000 other sets: 5.8 %
  EXPECT_EQ(reject_three, seeds);
}

TEST(Contours, CrossingsInterpolateBetweenRows) {
  // Rows at p 20, 22, 24, 26 MPa, q 0..3 MPa; breakage from B0 = 0.3: 0.4, 1.2, 2 points.
  const Path a =
      probe("a", {20e6, 22e6, 24e6, 26e6}, {0, 1e6, 2e6, 3e6}, {0.3, 0.304, 0.312, 0.32});
  // Breakage falling back after the level (a row of it counts; the first crossing does).
  const Path b = probe("b", {20e6, 21e6, 22e6, 23e6}, {0, 0, 0, 0}, {0.3, 0.31, 0.305, 0.33});
  const auto pts = contour_points({a, b}, 0.008, BreakageBasis::Points);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].probe, "a");
  EXPECT_NEAR(pts[0].p, 23e6, 1e-6); // half way from row 1 (0.4) to row 2 (1.2 points)
  EXPECT_NEAR(pts[0].q, 1.5e6, 1e-6);
  EXPECT_NEAR(pts[0].t, 1.5e6 * std::sqrt(5.0), 1e-6);
  EXPECT_NEAR(pts[0].dp, 2 / std::sqrt(5.0), 1e-15);
  EXPECT_NEAR(pts[0].dq, 1 / std::sqrt(5.0), 1e-15);
  EXPECT_EQ(pts[0].p0, 20e6);
  EXPECT_NEAR(pts[1].p, 20.8e6, 1e-6); // 0.8 of the way to row 1 (1 point)
  // Of intact: 1 % of the 70 % intact is 0.7 points, 3/8 of the way from 0.4 to 1.2 points.
  const auto intact = contour_points({a}, 0.01, BreakageBasis::Intact);
  ASSERT_EQ(intact.size(), 1u);
  EXPECT_NEAR(intact[0].p, 22.75e6, 1e-6);
  EXPECT_NEAR(intact[0].q, 1.375e6, 1e-6);
  // A level met at the last row counts; one above it is never reached.
  ASSERT_EQ(contour_points({a}, 0.02, BreakageBasis::Points).size(), 1u);
  EXPECT_NEAR(contour_points({a}, 0.02, BreakageBasis::Points)[0].p, 26e6, 1e-6);
  EXPECT_TRUE(contour_points({a}, 0.0201, BreakageBasis::Points).empty());
}

TEST(Contours, ProbesThroughABreakageFieldGiveItsEllipses) {
  const double M = 0.9, b0 = 0.3;
  const std::vector<Path> probes = field_probes(M, b0, 0.15, 1.05, 2000);
  const std::vector<double> levels{0.01, 0.04, 0.1}; // 0.1 points: 14.3 % of intact
  for (const BreakageBasis basis : {BreakageBasis::Intact, BreakageBasis::Points}) {
    const double per = basis == BreakageBasis::Intact ? 1.0 : 1.0 / (1 - b0);
    const ContourComparison c = fit_contours(probes, levels, basis);
    EXPECT_EQ(c.basis, basis);
    ASSERT_EQ(c.points.size(), 3u);
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const double pc = 40e6 + levels[l] * per * 200e6;
      EXPECT_EQ(c.points[l].size(), 8u);
      EXPECT_NEAR(c.separate[l].M.value, M, 1e-6);
      EXPECT_NEAR(c.separate[l].pc[0].value, pc, 1e-6 * pc);
      EXPECT_NEAR(c.shared.pc[l].value, pc, 1e-6 * pc);
    }
    EXPECT_NEAR(c.shared.M.value, M, 1e-6);
  }
}

TEST(Contours, ProbesThatNeverReachALevelContributeNothing) {
  // Probes a..h to 1.05 times the distance to the 10 % ellipse, a and b cut at 90 % of it.
  std::vector<Path> probes = field_probes(0.9, 0.3, 0.1, 1.05, 2000);
  for (const std::size_t i : {0u, 1u})
    for (auto* v : {&probes[i].rows.p, &probes[i].rows.q, &probes[i].rows.breakage})
      v->resize(1800);
  const auto pts = contour_points(probes, 0.1, BreakageBasis::Intact);
  ASSERT_EQ(pts.size(), 6u);
  EXPECT_EQ(pts.front().probe, "c");
  const EllipseFit f = fit_rays({pts});
  EXPECT_EQ(f.n_points, 6u);
  EXPECT_NEAR(f.M.value, 0.9, 1e-6);
  EXPECT_NEAR(f.pc[0].value, 60e6, 60);
}

TEST(Contours, TooFewPointsBadLevelsOrOneRayAreErrors) {
  const std::vector<Path> probes = field_probes(0.9, 0.3, 0.1, 1.05, 200);
  std::vector<Path> two(probes.begin(), probes.begin() + 2);
  try {
    fit_contours(two, {0.02}, BreakageBasis::Intact);
    FAIL() << "two probes fitted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 crossing points"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
  // A level no probe reaches, among good ones.
  EXPECT_THROW(fit_contours(probes, {0.02, 0.5}, BreakageBasis::Intact), InputError);
  auto pts = ellipse_points(0.9, 45e6, 0.02);
  pts.resize(2);
  EXPECT_THROW(fit_rays({pts}), InputError);
  EXPECT_THROW(contour_points(probes, 0, BreakageBasis::Points), InputError);
  EXPECT_THROW(contour_points(probes, 1.5, BreakageBasis::Points), InputError);
  // Three probes along one ray pin one combination of M and pc, not both.
  const std::vector<Path> one_ray{probes[2], probes[2], probes[2]};
  try {
    fit_contours(one_ray, {0.02}, BreakageBasis::Intact);
    FAIL() << "one ray fitted";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("not identified"), std::string::npos) << e.what();
  }
  Path no_breakage = probes[0];
  no_breakage.rows.breakage.clear();
  EXPECT_THROW(contour_points({no_breakage}, 0.02, BreakageBasis::Points), InputError);
}
