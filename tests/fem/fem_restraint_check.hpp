// The end-restraint check shared by the rough-platen tests of the cylinder (axisymmetric,
// test_fem_rough.cpp) and of the prism (3-D, test_fem_rough3d.cpp): the same physics on two
// geometries, so one set of assertions.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <vector>

namespace clastic::fem::test {

/// `apparent_modulus(H/D, nu, rough)`: axial stress over axial strain of the specimen [Pa].
/// Elastic, nu = 0.3: smooth platens give E (homogeneous); rough ones give more than E and less
/// than the oedometric modulus (exact bounds of the discrete problem: unconstrained and fully
/// constrained lateral strain), decreasing with slenderness; end zones of fixed length make the
/// excess halve from H/D = 2 to 4 ([1.7, 2.3]: the two end zones still interact a little at
/// H = 2D, and the cells, 0.125 D, resolve the platen corner's singular stress only
/// approximately).
inline void
expect_end_restraint_fades(const std::function<double(double, double, bool)>& apparent_modulus,
                           double E, const char* specimen) {
  const double nu = 0.3;
  const double e_oed = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  EXPECT_NEAR(apparent_modulus(1, nu, false) / E, 1.0, 1e-9) << "smooth: homogeneous";
  const std::vector<double> hd{0.5, 1, 2, 4};
  std::vector<double> excess;
  for (double s : hd) {
    const double e = apparent_modulus(s, nu, true);
    std::printf("%s, rough platens, H/D = %.1f: E_app / E = %.6f (E_oed / E = %.4f)\n", specimen, s,
                e / E, e_oed / E);
    EXPECT_GT(e, E * (1 + 1e-6)) << "H/D " << s;
    EXPECT_LT(e, e_oed) << "H/D " << s;
    excess.push_back(e / E - 1);
  }
  for (std::size_t i = 1; i < excess.size(); ++i)
    EXPECT_LT(excess[i], excess[i - 1]);
  const double halving = excess[2] / excess[3];
  std::printf("%s: excess ratio H/D 2 -> 4: %.3f\n", specimen, halving);
  EXPECT_GT(halving, 1.7);
  EXPECT_LT(halving, 2.3);
}

} // namespace clastic::fem::test
