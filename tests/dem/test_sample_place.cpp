// Sample preparation, step 1 (sample_prepare.hpp): the box of a macro void ratio and random
// sequential placement of exo-spheres without overlap.
#include "clastic/core/error.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace clastic;
using namespace clastic::dem;

TEST(SamplePlace, BoxEdgeGivesTheMacroVoidRatio) {
  // e = L^3 / (n pi D^3 / 6) - 1 (sample.hpp); docs/soil-samples.md (Placement): 159 grains at
  // e = 0.5 fill a cube of about 5.0 D (4.9984), 389 grains about 6.7 D (6.7351).
  const double D = 5e-4;
  for (double e0 : {0.3, 0.5, 1.0}) {
    const double L = box_edge_for(159, D, e0);
    EXPECT_NEAR(L * L * L / (159 * std::numbers::pi * D * D * D / 6) - 1, e0, 1e-12);
  }
  EXPECT_NEAR(box_edge_for(159, D, 0.5) / D, 4.9984, 1e-4);
  EXPECT_NEAR(box_edge_for(389, D, 0.5) / D, 6.7351, 1e-4);
}

TEST(SamplePlace, SpheresDoNotOverlapAndStayInsideTheBox) {
  // 400 spheres at solid fraction 0.25 (below the random-addition jamming limit of 0.38, which
  // the walls lower in a box of 9 diameters): every
  // pair at least one diameter apart and every sphere inside the cube, checked over all pairs
  // (independent of the cell grid the placement uses).
  const int n = 400;
  const double d = 1.0;
  const double edge = std::cbrt(n * std::numbers::pi / 6 / 0.25) * d;
  const auto c = place_spheres(n, d, edge, 7, 1000);
  ASSERT_EQ(c.size(), std::size_t(n));
  double dmin = 1e300;
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(c[i][a], 0.5 * d);
      EXPECT_LE(c[i][a], edge - 0.5 * d);
    }
    for (int j = i + 1; j < n; ++j)
      dmin = std::min(dmin, norm(c[i] - c[j]));
  }
  EXPECT_GE(dmin, d);
  // Unbiased: the placement is symmetric under reflections of the box, so the mean centre is
  // the box centre in expectation; the standard error of the mean of n points spread over
  // [d/2, edge - d/2] is at most span / sqrt(12 n): 4 standard errors.
  const double span = edge - d;
  for (int a = 0; a < 3; ++a) {
    double m = 0;
    for (const auto& x : c)
      m += x[a];
    m /= n;
    EXPECT_NEAR(m, 0.5 * edge, 4 * span / std::sqrt(12.0 * n)) << "axis " << a;
  }
}

TEST(SamplePlace, SameSeedSamePlacementOtherSeedAnother) {
  const auto a = place_spheres(50, 1.0, 6.0, 11, 1000);
  const auto b = place_spheres(50, 1.0, 6.0, 11, 1000);
  const auto c = place_spheres(50, 1.0, 6.0, 12, 1000);
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(a[i] == b[i]);
  EXPECT_FALSE(a[0] == c[0]);
}

TEST(SamplePlace, ImpossiblePlacementIsAnErrorNamingTheRemedy) {
  // Solid fraction 0.6 is beyond random sequential addition (jamming about 0.38).
  const int n = 100;
  const double edge = std::cbrt(n * std::numbers::pi / 6 / 0.6);
  try {
    (void)place_spheres(n, 1.0, edge, 3, 2000);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("placement_fraction"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)place_spheres(1, 2.0, 1.5, 3, 10), NumericalError); // does not fit at all
}
