// The staged estimate against the laws that made the synthetic data: the NCL and swelling line
// of MCC are straight in v - ln p (lambda, kappa exactly), the breakage of breakage Cam Clay is
// its Weibull law of pc = p on isotropic loading (n_B, p_B exactly), and the shear probes'
// plateaus approach M from below (at 30 % axial strain at constant p: reached).
#include "clastic/calibration/synthetic.hpp"

#include "clastic/calibration/staged.hpp"

#include <gtest/gtest.h>

using namespace clastic;
using namespace clastic::calibration;
using namespace clastic::calibration::synthetic;

TEST(StagedEstimate, ClassicalConstructionsOnSyntheticPaths) {
  const auto mat = constitutive::build_material(constitutive::material_values(
      "breakage_cam_clay",
      {{"M", 1.25}, {"lambda", 0.2}, {"kappa", 0.02}, {"p_B", 1.8e8}, {"n_B", 0.7}}));
  ForwardOptions fo;
  fo.increments = 100;
  std::vector<Path> paths;
  // Rows at the driver's increments (equal steps of p): no interpolation between them.
  paths.push_back(observed(
      *mat, template_path("load", Control::Isotropic, 1, 0, 5e6, 0.9, 5e6, 0, 100, 40e6), fo));
  const Path& load = paths.back();
  paths.push_back(
      observed(*mat,
               template_path("unload", Control::Isotropic, -1, 0, 40e6, load.rows.e.back(), 40e6,
                             load.rows.breakage.back(), 100, 20e6),
               fo));
  const double e_un = paths.back().rows.e.back(), b_un = paths.back().rows.breakage.back();
  paths.push_back(observed(
      *mat, template_path("g", Control::ProbeStrain, 0, 1, 20e6, e_un, 40e6, b_un, 40, 0.3), fo));
  const StagedEstimate est = staged_estimate(paths);
  EXPECT_NEAR(est.values.at("lambda"), 0.2, 1e-9);
  EXPECT_NEAR(est.values.at("kappa"), 0.02, 1e-9);
  EXPECT_NEAR(est.values.at("n_B"), 0.7, 1e-6);
  EXPECT_NEAR(est.values.at("p_B"), 1.8e8, 1e-5 * 1.8e8);
  EXPECT_LE(est.values.at("M"), 1.25 * (1 + 1e-9)); // the plateau is approached from below
  EXPECT_GT(est.values.at("M"), 0.9 * 1.25);
  EXPECT_FALSE(est.notes.at("lambda").empty());
}
