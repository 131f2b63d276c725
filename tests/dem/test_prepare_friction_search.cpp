// The compaction friction search (sample_e_control.hpp) on functions e(mu) with known answers,
// no DEM: the order of the evaluations (mu_max, 0, then midpoints of the bracket), the stop at
// the tolerance, the bisection's bracket invariant for either orientation and for a non-monotone
// e(mu), the two kinds of unreachable e0 (nothing bisected), and the best kept when the
// evaluations run out.
#include "clastic/dem/samples/sample_e_control.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace clastic::dem;

namespace {

/// An evaluator from a function e(mu), counting its calls.
template <class F> CompactionEvaluator from(F f, std::vector<double>* called = nullptr) {
  return [f, called](double mu) {
    if (called) called->push_back(mu);
    CompactionEvaluation ev;
    ev.friction = mu;
    ev.e = f(mu);
    ev.e_compaction = ev.e;
    ev.converged = true;
    return ev;
  };
}

/// Replays the bisection from the recorded evaluations: every midpoint after the two ends must
/// be the midpoint of the current bracket, and the bracket after it the half whose ends' e lie
/// on either side of e0. Independent of the implementation's bookkeeping.
void expect_bisection(const CompactionSearch& s, double e0, double mu_max) {
  ASSERT_GE(s.evaluations.size(), 2u);
  EXPECT_EQ(s.evaluations[0].friction, mu_max);
  EXPECT_EQ(s.evaluations[1].friction, 0.0);
  double a = 0, b = mu_max, ea = s.evaluations[1].e, eb = s.evaluations[0].e;
  for (std::size_t k = 2; k < s.evaluations.size(); ++k) {
    ASSERT_LT((ea - e0) * (eb - e0), 0.0)
        << "bracket without a sign change before evaluation " << k;
    const double mid = s.evaluations[k].friction, em = s.evaluations[k].e;
    EXPECT_EQ(mid, 0.5 * (a + b)) << "evaluation " << k;
    if ((em - e0) * (ea - e0) > 0) {
      a = mid;
      ea = em;
    } else {
      b = mid;
      eb = em;
    }
  }
}

/// The kept evaluation is the closest to e0, the first of equals.
void expect_best(const CompactionSearch& s, double e0) {
  for (std::size_t k = 0; k < s.evaluations.size(); ++k) {
    const double gap = std::abs(s.evaluations[k].e - e0), kept = std::abs(s.kept().e - e0);
    if (k < s.best)
      EXPECT_GT(gap, kept) << k;
    else
      EXPECT_GE(gap, kept) << k;
  }
}

} // namespace

TEST(FrictionSearch, LinearEOfMuIsBisectedToTheTolerance) {
  // e(mu) = 0.30 + 0.30 mu on [0, 0.5]; e0 = 0.41 at mu* = 0.3667. Bisection: 0.25 (0.375, low),
  // 0.375 (0.4125, within 0.005): met at the 4th evaluation, by hand.
  const auto e = [](double mu) { return 0.30 + 0.30 * mu; };
  std::vector<double> called;
  const CompactionSearch s = search_compaction_friction(0.41, 0.005, 0.5, 12, from(e, &called));
  EXPECT_TRUE(s.met);
  EXPECT_TRUE(s.reachable);
  EXPECT_EQ(called, (std::vector<double>{0.5, 0.0, 0.25, 0.375}));
  EXPECT_EQ(s.best, 3u);
  EXPECT_NEAR(s.kept().e, 0.41, 0.005);
  expect_bisection(s, 0.41, 0.5);
  expect_best(s, 0.41);
}

TEST(FrictionSearch, BracketWidthHalvesUntilTheTolerance) {
  // A steep e(mu) and a tight tolerance: after the two ends, k midpoints leave a bracket of
  // mu_max / 2^k; with slope 0.3 the error bound 0.3 mu_max / 2^k <= 1e-4 needs k = 11 at
  // most (0.3 x 0.5 / 2^11 = 7.3e-5): 13 evaluations at most, and the search meets 1e-4.
  const auto e = [](double mu) { return 0.30 + 0.30 * mu; };
  const double e0 = 0.30 + 0.30 * 0.123456; // not a dyadic midpoint
  const CompactionSearch s = search_compaction_friction(e0, 1e-4, 0.5, 100, from(e));
  EXPECT_TRUE(s.met);
  EXPECT_LE(s.evaluations.size(), 13u);
  EXPECT_NEAR(s.kept().e, e0, 1e-4);
  expect_bisection(s, e0, 0.5);
}

TEST(FrictionSearch, DecreasingEOfMuIsBisectedToo) {
  // Where more friction gave a denser sample, the sign rule still keeps the sign change.
  const auto e = [](double mu) { return 0.50 - 0.20 * mu; };
  const CompactionSearch s = search_compaction_friction(0.437, 0.001, 1.0, 30, from(e));
  EXPECT_TRUE(s.met);
  EXPECT_NEAR(s.kept().e, 0.437, 0.001);
  expect_bisection(s, 0.437, 1.0);
}

TEST(FrictionSearch, NonMonotoneEOfMuKeepsASignChangeAndMeetsTheTolerance) {
  // e rises with mu but wiggles (one placement's jammed states): not monotone anywhere near
  // e0; the bisection needs only a sign change at the bracket's ends, which it keeps, and a
  // continuous e(mu) with a sign change meets any tolerance.
  const auto e = [](double mu) { return 0.30 + 0.30 * mu + 0.03 * std::sin(60.0 * mu); };
  const CompactionSearch s = search_compaction_friction(0.40, 0.002, 0.5, 40, from(e));
  EXPECT_TRUE(s.met);
  EXPECT_NEAR(s.kept().e, 0.40, 0.002);
  expect_bisection(s, 0.40, 0.5);
  expect_best(s, 0.40);
}

TEST(FrictionSearch, EndsWithinTheToleranceStopAtOnce) {
  const auto e = [](double mu) { return 0.30 + 0.30 * mu; };
  std::vector<double> called;
  CompactionSearch s = search_compaction_friction(0.452, 0.005, 0.5, 12, from(e, &called));
  EXPECT_TRUE(s.met);
  EXPECT_EQ(called, (std::vector<double>{0.5}));
  called.clear();
  s = search_compaction_friction(0.296, 0.005, 0.5, 12, from(e, &called));
  EXPECT_TRUE(s.met);
  EXPECT_EQ(called, (std::vector<double>{0.5, 0.0}));
  EXPECT_EQ(s.best, 1u);
}

TEST(FrictionSearch, E0OutsideTheEndsIsUnreachableAfterTwoEvaluations) {
  const auto e = [](double mu) { return 0.30 + 0.30 * mu; };
  for (const double e0 : {0.46, 0.8, 0.294, 0.1}) {
    std::vector<double> called;
    const CompactionSearch s = search_compaction_friction(e0, 0.005, 0.5, 12, from(e, &called));
    EXPECT_FALSE(s.reachable) << e0;
    EXPECT_FALSE(s.met) << e0;
    EXPECT_EQ(called, (std::vector<double>{0.5, 0.0})) << e0;
    EXPECT_DOUBLE_EQ(s.evaluations[0].e, 0.30 + 0.30 * 0.5);
    EXPECT_DOUBLE_EQ(s.evaluations[1].e, 0.30);
  }
}

TEST(FrictionSearch, EvaluationsRunOutAndTheBestIsKept) {
  // A jump at mu = 0.2 (0.30 below, 0.45 from there) straddles e0 = 0.40: no mu meets it, the
  // bracket closes on the jump, and after max_evaluations the closest e (0.45, first at mu_max)
  // is kept, not met.
  const auto e = [](double mu) { return mu < 0.2 ? 0.30 : 0.45; };
  const CompactionSearch s = search_compaction_friction(0.40, 0.005, 0.5, 9, from(e));
  EXPECT_FALSE(s.met);
  EXPECT_TRUE(s.reachable);
  EXPECT_EQ(s.evaluations.size(), 9u);
  EXPECT_EQ(s.best, 0u);
  expect_bisection(s, 0.40, 0.5);
  const double a = s.evaluations.back().friction;
  EXPECT_NEAR(a, 0.2, 0.5 / 128); // 7 midpoints: a bracket of 0.5 / 2^7 around the jump
}
