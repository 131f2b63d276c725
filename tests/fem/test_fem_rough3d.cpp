// Rough (glued) platens on the 3-D specimen: a square prism of width D and height H, axial
// direction x, modelled as the eighth x, y, z >= 0 (rollers on the symmetry planes x0, y0, z0),
// the platen x1 displaced along x and, when rough, glued (u_y = u_z = 0 on x1). The axisymmetric
// cylinder of test_fem_rough.cpp has the same physics; here the restraint acts in two lateral
// directions at once and the platen has corners. What must hold:
//  - elastic, exact for the discrete problem too (minimum of potential energy over nested
//    spaces): the homogeneous smooth solution is in the FE space, so E_app(smooth) = E; the
//    rough space is the smooth one with constraints added, so E_app(rough) >= E; the
//    oedometric field (u_y = u_z = 0 everywhere, linear) is in the rough space, so
//    E_app(rough) <= E_oed = E (1 - nu) / ((1 + nu)(1 - 2 nu)); with nu = 0 nothing is
//    restrained and rough = smooth = E;
//  - Saint-Venant: the restraint is felt over a length of order D at each end, so the excess
//    E_app / E - 1 falls like D / H and the rough specimen tends to the smooth one as H/D grows;
//  - into plasticity (drained MCC, cell pressure on y1 z1): the run converges with finite
//    values, the glued ends carry more axial stress than smooth platens at the same platen
//    displacement, the state is no longer uniform, and the material glued to the platen (a
//    "dead zone", Rowe & Barden 1964) strains plastically less than the specimen's centre.
#include "fem_restraint_check.hpp"
#include "fem_test_util.hpp"

#include "clastic/core/record.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace clastic;
using namespace clastic::fem;
using namespace clastic::fem::test;

namespace {

constexpr double E = 1e8;

/// The eighth of the prism: half height H/2 along x, half width D/2 = 0.5 along y and z.
/// Cells of 0.125 (4 across the half width), Q`degree`; `extra` adds lines (loads, output).
std::string prism(double slenderness, int degree, const std::string& material,
                  const std::string& loading, double platen_displacement, bool rough,
                  const std::string& extra) {
  const double half_h = 0.5 * slenderness;
  const int nx = static_cast<int>(std::lround(half_h / 0.125));
  return fmt::format(
      "mesh: {{dim: 3, degree: {}, lx: {}, ly: 0.5, lz: 0.5, nx: {}, ny: 4, nz: 4}}\n"
      "material: {}\n"
      "{}"
      "boundary:\n"
      "  - {{face: x0, kind: displacement, component: x}}\n"
      "  - {{face: y0, kind: displacement, component: y}}\n"
      "  - {{face: z0, kind: displacement, component: z}}\n"
      "  - {{face: x1, kind: displacement, component: x, rate: {}}}\n"
      "{}{}",
      degree, half_h, nx, material, loading, platen_displacement,
      rough ? "  - {face: x1, kind: displacement, component: y}\n"
              "  - {face: x1, kind: displacement, component: z}\n"
            : "",
      extra);
}

/// Apparent Young's modulus (mean axial stress / axial strain) of the elastic prism.
double apparent_modulus(double slenderness, double nu, bool rough) {
  const double half_h = 0.5 * slenderness, strain = 1e-4;
  const auto yaml = prism(
      slenderness, 2, fmt::format("{{model: linear_elastic, E: {}, nu: {}}}", E, nu),
      "loading: {load_factor_end: 1, load_step: 1, load_step_max: 1}\noutput: {monitor_face: x1}\n",
      -strain * half_h, rough, "");
  const auto rep = run_yaml(yaml);
  EXPECT_EQ(rep.status, RunStatus::Completed) << rep.message;
  const auto& s = rep.steps.back();
  const double area = 0.25; // the quarter cross-section the load acts on
  return (s.load / area) / (s.settlement / half_h);
}

} // namespace

TEST(FemRough3d, ElasticWithoutPoissonEffectRoughEqualsSmooth) {
  // 1e-9: the homogeneous uniaxial-strain field solves both problems exactly (round-off and
  // the Krylov tolerance 1e-12 remain).
  EXPECT_NEAR(apparent_modulus(1, 0.0, true) / E, 1.0, 1e-9);
  EXPECT_NEAR(apparent_modulus(1, 0.0, false) / E, 1.0, 1e-9);
}

TEST(FemRough3d, ElasticRestraintStiffensAndFadesWithSlenderness) {
  expect_end_restraint_fades(apparent_modulus, E, "3-D prism");
}

namespace {

struct PlasticRun {
  std::vector<double> axial_stress; ///< mean axial stress per step [Pa]
  double spread = 0;                ///< stress spread at the last step [Pa]
  double yielded = 0;               ///< yielded fraction at the last step
  double eq_centre = 0;             ///< plastic shear strain of the cell at the centre
  double eq_platen = 0;             ///< ... of the cell glued to the platen's centre
};

/// Drained triaxial compression of the prism H/D = 1: cell pressure p0 on y1 and z1, OCR 1.5
/// (wet side, hardening), platen to eps_a = 0.1 in 10 fixed steps; Q1 (the elastic tests
/// above use Q2; here the point is the converged plastic run, and Q1 keeps it fast).
PlasticRun drained(bool rough) {
  const double p0 = 1e5, ea = 0.1, half_h = 0.5;
  const int n = 10;
  const ScratchDir dir(rough ? "rough3d_rough" : "rough3d_smooth");
  const auto yaml = prism(
      1.0, 1, "{model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}",
      fmt::format("initial_stress: {{kind: isotropic, p0: {}, ocr: 1.5, e0: 0.6}}\n"
                  "loading: {{load_factor_end: 1, load_step: {}, load_step_max: {}, growth: 1}}\n",
                  p0, 1.0 / n, 1.0 / n),
      -ea * half_h, rough,
      fmt::format("  - {{face: y1, kind: pressure, value: {}}}\n"
                  "  - {{face: z1, kind: pressure, value: {}}}\n",
                  p0, p0) +
          dir.output("monitor_face: x1"));
  const auto rep = run_yaml(yaml, MPI_COMM_WORLD, true);
  EXPECT_EQ(rep.status, RunStatus::Completed) << rep.message;
  EXPECT_EQ(rep.steps.size(), static_cast<std::size_t>(n + 1)) << "fixed steps, no cut-back";
  PlasticRun out;
  for (const auto& s : rep.steps) {
    EXPECT_TRUE(std::isfinite(s.load) && std::isfinite(s.internal[0]) &&
                std::isfinite(s.stress.norm()));
    out.axial_stress.push_back(s.load / 0.25);
  }
  out.spread = rep.steps.back().stress_spread;
  out.yielded = rep.steps.back().yielded_fraction;
  // The cells at the centre (0, 0, 0) and at the platen's centre (H/2, 0, 0) from the record's
  // final state: the cell centres nearest to those points.
  const RecordReader r(dir.record());
  const auto pos = r.reals("final/position");
  const auto eq = r.reals("final/eps_q_p");
  const auto nearest = [&](double x) {
    std::size_t best = 0;
    double d_best = 1e300;
    for (std::size_t c = 0; c < eq.size(); ++c) {
      const double d = std::hypot(pos[3 * c] - x, pos[3 * c + 1], pos[3 * c + 2]);
      if (d < d_best) d_best = d, best = c;
    }
    return eq[best];
  };
  out.eq_centre = nearest(0.0);
  out.eq_platen = nearest(half_h);
  return out;
}

} // namespace

TEST(FemRough3d, PlasticRunConvergesAndShowsEndRestraint) {
  const auto smooth = drained(false), rough = drained(true);
  ASSERT_EQ(smooth.axial_stress.size(), rough.axial_stress.size());
  for (std::size_t i = 1; i < smooth.axial_stress.size(); ++i)
    EXPECT_GT(rough.axial_stress[i], smooth.axial_stress[i]) << "step " << i;
  std::printf("3-D prism, axial stress at eps_a 0.1: smooth %.1f Pa, rough %.1f Pa (+%.2f %%)\n",
              smooth.axial_stress.back(), rough.axial_stress.back(),
              100 * (rough.axial_stress.back() / smooth.axial_stress.back() - 1));
  std::printf("eps_q_p: smooth centre %.4e platen %.4e; rough centre %.4e platen %.4e\n",
              smooth.eq_centre, smooth.eq_platen, rough.eq_centre, rough.eq_platen);
  // Smooth: homogeneous (the spread is round-off against p0 = 1e5 Pa), every point yielding.
  EXPECT_LT(smooth.spread, 1e-8 * 1e5);
  EXPECT_NEAR(smooth.eq_platen, smooth.eq_centre, 1e-8 * smooth.eq_centre);
  EXPECT_GT(smooth.yielded, 0.999);
  // Rough: non-uniform, and the dead zone at the platen strains plastically less than the
  // centre.
  EXPECT_GT(rough.spread, 1e-2 * 1e5);
  EXPECT_LT(rough.eq_platen, rough.eq_centre);
}
