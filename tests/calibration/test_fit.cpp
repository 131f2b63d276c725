// The calibration against synthetic truths: observations made by the forward model from known
// parameters along the seed paper's protocol and written in the DEM record layout; the fit must
// find the parameters back, and say so when the data cannot pin one.
#include "synthetic.hpp"

#include "clastic/calibration/fit.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

using namespace clastic;
using namespace clastic::calibration;
using namespace clastic::calibration::testing;

namespace {

struct Truth {
  std::map<std::string, double> values{{"M", 1.25}, {"lambda", 0.2}, {"kappa", 0.02}, {"nu", 0.25}};
};

ForwardOptions forward_options() {
  ForwardOptions fo;
  fo.increments = 100;
  return fo;
}

/// The protocol: isotropic 5 -> 40 MPa, unloading to 20 MPa, probes a..h (or none).
std::string make_record(const std::map<std::string, double>& truth, bool probes) {
  const auto mat = constitutive::build_material(constitutive::material_values("mcc", truth));
  const ForwardOptions fo = forward_options();
  const Path load = observed(*mat, template_path("load", Control::Isotropic, 1, 0, 5e6, 0.9, 5e6, 0, 40, 40e6), fo);
  const Path unload = observed(*mat, template_path("unload", Control::Isotropic, -1, 0, 40e6,
                                                   load.rows.e.back(), 40e6, 0, 20, 20e6), fo);
  std::vector<Path> fan;
  std::vector<Probe> spec;
  if (probes)
    for (const Probe& pr : paper_probes()) {
      fan.push_back(observed(*mat, template_path(pr.name, pr.control, pr.dp, pr.dq, 20e6,
                                                 unload.rows.e.back(), 40e6, 0, 30, pr.extent),
                             fo));
      spec.push_back(pr);
    }
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("clastic_calibration_" + std::to_string(::getpid()) +
                             (probes ? "_fan" : "_iso") + ".h5"))
                               .string();
  write_lab_record(file, load, unload, fan, spec);
  return file;
}

CalibrationSetup setup_for(const std::string& record, bool probes) {
  CalibrationSetup s;
  s.model = "mcc";
  s.fixed = {{"M", 1.1}, {"lambda", 0.25}, {"kappa", 0.03}, {"nu", 0.25}}; // starts, off the truth
  s.free = {{"lambda", 0.05, 0.6, true, ""}, {"kappa", 0.01, 0.5, true, "lambda"},
            {"M", 0.6, 2.0, true, ""}};
  Selection sel;
  sel.stages = {"load", "unload"};
  if (probes) sel.probes = {"a", "b", "c", "d", "e", "f", "g", "h"};
  s.paths = read_lab_record(record, sel, "test");
  s.forward = forward_options();
  s.optimiser.starts = 4;
  s.optimiser.threads = 2;
  s.optimiser.global_check = false;
  return s;
}

} // namespace

// Without noise the objective at the optimum is below 1e-10 and the parameters are found to
// 1e-6: the observations pass through the record layout and back unchanged, and the forward
// model at the truth reproduces them exactly.
TEST(Calibration, RecoversTheTruthFromANoiseFreeFan) {
  const Truth truth;
  const std::string rec = make_record(truth.values, true);
  const CalibrationSetup s = setup_for(rec, true);
  ASSERT_EQ(s.paths.size(), 10u);
  std::vector<double> x_true = {0.2, 0.1, 1.25}; // kappa as a fraction of lambda
  EXPECT_LT(objective(s, x_true), 1e-16) << "the forward model at the truth";
  const FitResult r = calibrate(s);
  EXPECT_LT(r.objective, 1e-10);
  ASSERT_EQ(r.names, (std::vector<std::string>{"lambda", "kappa", "M"}));
  EXPECT_NEAR(r.estimate[0], 0.2, 1e-6 * 0.2);
  EXPECT_NEAR(r.estimate[1], 0.02, 1e-6 * 0.02);
  EXPECT_NEAR(r.estimate[2], 1.25, 1e-6 * 1.25);
  EXPECT_EQ(r.starts_at_optimum, r.starts.size());
  for (const auto& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
  std::filesystem::remove(rec);
}

// Isotropic loading and unloading alone say nothing about M (q = 0 throughout: the yield
// condition at q = 0 is p = pc whatever M): reported as not identified, in words, while
// lambda and kappa are found.
TEST(Calibration, IsotropicDataAloneDoNotIdentifyM) {
  const Truth truth;
  const std::string rec = make_record(truth.values, false);
  CalibrationSetup s = setup_for(rec, false);
  const FitResult r = calibrate(s);
  EXPECT_NEAR(r.estimate[0], 0.2, 1e-6 * 0.2);
  EXPECT_NEAR(r.estimate[1], 0.02, 1e-6 * 0.02);
  bool said = false;
  for (const auto& w : r.warnings) said = said || w.rfind("M is not identified", 0) == 0;
  EXPECT_TRUE(said) << "warnings: " << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(std::isinf(r.upper[2]));
  std::filesystem::remove(rec);
}
