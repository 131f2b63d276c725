// Rough (glued) platens: u_r = 0 where the specimen touches the platens, on an axisymmetric
// cylinder (radius R = D/2, half height H/2 above the symmetry plane y0). End restraint makes
// the specimen non-homogeneous; what must hold:
//  - elastic, exact bounds from the minimum of potential energy: adding kinematic constraints
//    can only stiffen, so E <= E_app(rough) <= E_oed = E (1 - nu) / ((1 + nu)(1 - 2 nu)) (the
//    oedometer holds u_r = 0 everywhere); with nu = 0 there is no lateral strain to restrain
//    and rough = smooth = E exactly;
//  - the restraint is felt over a length of order D at each end (Saint-Venant), so the excess
//    E_app / E - 1 falls like D / H as the specimen grows slender, and the rough result tends
//    to the smooth one;
//  - into plasticity (drained MCC) the run stays converged and the restrained ends carry more
//    axial stress than the smooth specimen at the same platen displacement.
#include "fem_restraint_check.hpp"
#include "fem_test_util.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace clastic;
using namespace clastic::fem;
using namespace clastic::fem::test;

namespace {

constexpr double E = 1e8;

/// Apparent Young's modulus (mean axial stress / axial strain) of an elastic cylinder of
/// slenderness H/D under a small platen displacement, rough or smooth platens.
double apparent_modulus(double slenderness, double nu, bool rough) {
  const double R = 0.5, half_h = slenderness * R; // D = 1
  const int nr = 6, nz = static_cast<int>(std::lround(6 * slenderness));
  const double strain = 1e-4;
  const std::string yaml = fmt::format(
      "mesh: {{dim: 2, axisymmetric: true, degree: 2, lx: {}, ly: {}, nx: {}, ny: {}}}\n"
      "material: {{model: linear_elastic, E: {}, nu: {}}}\n"
      "loading: {{load_factor_end: 1, load_step: 1, load_step_max: 1}}\n"
      "output: {{monitor_face: y1}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: y1, kind: displacement, component: y, rate: {}}}\n"
      "{}",
      R, half_h, nr, nz, E, nu, -strain * half_h,
      rough ? "  - {face: y1, kind: displacement, component: x}\n" : "");
  const auto rep = run_yaml(yaml);
  EXPECT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const auto& s = rep.steps.back();
  const double area = std::numbers::pi * R * R;
  return (s.load / area) / (s.settlement / half_h);
}

} // namespace

TEST(FemRough, ElasticWithoutPoissonEffectRoughEqualsSmooth) {
  // 1e-9: the homogeneous uniaxial-strain field solves both problems exactly (round-off and
  // the Krylov tolerance 1e-12 remain).
  EXPECT_NEAR(apparent_modulus(1, 0.0, true) / E, 1.0, 1e-9);
  EXPECT_NEAR(apparent_modulus(1, 0.0, false) / E, 1.0, 1e-9);
}

TEST(FemRough, ElasticRestraintStiffensAndFadesWithSlenderness) {
  expect_end_restraint_fades(apparent_modulus, E, "cylinder");
}

namespace {

std::vector<double> mcc_axial_stress(bool rough) {
  // Drained triaxial, cell pressure p0 on the mantle, OCR 1.5 (wet side, hardening), H/D = 1.
  const double p0 = 1e5, ea = 0.1;
  const int n = 20;
  const std::string yaml = fmt::format(
      "mesh: {{dim: 2, axisymmetric: true, degree: 2, lx: 0.5, ly: 0.5, nx: 6, ny: 6}}\n"
      "material: {{model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}}\n"
      "initial_stress: {{kind: isotropic, p0: {}, ocr: 1.5, e0: 0.6}}\n"
      "loading: {{load_factor_end: 1, load_step: {}, load_step_max: {}, growth: 1}}\n"
      "output: {{monitor_face: y1}}\n"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: y1, kind: displacement, component: y, rate: {}}}\n"
      "  - {{face: x1, kind: pressure, value: {}}}\n"
      "{}",
      p0, 1.0 / n, 1.0 / n, -ea * 0.5, p0,
      rough ? "  - {face: y1, kind: displacement, component: x}\n" : "");
  const auto rep = run_yaml(yaml);
  EXPECT_EQ(rep.status, RunStatus::Completed) << rep.message;
  std::vector<double> sa;
  for (const auto& s : rep.steps) {
    EXPECT_TRUE(std::isfinite(s.load));
    sa.push_back(s.load / (std::numbers::pi * 0.25));
  }
  if (rough) {
    EXPECT_GT(rep.steps.back().stress_spread, 1e3) << "rough: non-homogeneous";
  }
  EXPECT_GT(rep.steps.back().yielded_fraction, 0.9);
  return sa;
}

} // namespace

TEST(FemRough, PlasticRunConvergesAndEndRestraintCarriesMore) {
  const auto smooth = mcc_axial_stress(false), rough = mcc_axial_stress(true);
  ASSERT_EQ(smooth.size(), rough.size());
  for (std::size_t i = 1; i < smooth.size(); ++i)
    EXPECT_GT(rough[i], smooth[i]) << "step " << i;
  std::printf("axial stress at eps_a 0.1: smooth %.1f Pa, rough %.1f Pa (+%.2f %%)\n",
              smooth.back(), rough.back(), 100 * (rough.back() / smooth.back() - 1));
}
