// The calibration against synthetic truths: observations made by the forward model from known
// parameters along the seed paper's protocol and written in the DEM record layout; the fit must
// find the parameters back, and say so when the data cannot pin one.
#include "clastic/calibration/synthetic.hpp"

#include "clastic/calibration/fit.hpp"
#include "clastic/calibration/io.hpp"
#include "clastic/constitutive/element_test_io.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <unistd.h>

using namespace clastic;
using namespace clastic::calibration;
using namespace clastic::calibration::synthetic;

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
  const Path load = observed(
      *mat, template_path("load", Control::Isotropic, 1, 0, 5e6, 0.9, 5e6, 0, 40, 40e6), fo);
  const Path unload = observed(*mat,
                               template_path("unload", Control::Isotropic, -1, 0, 40e6,
                                             load.rows.e.back(), 40e6, 0, 20, 20e6),
                               fo);
  std::vector<Path> fan;
  std::vector<Probe> spec;
  if (probes)
    for (const Probe& pr : paper_probes()) {
      fan.push_back(observed(*mat,
                             template_path(pr.name, pr.control, pr.dp, pr.dq, 20e6,
                                           unload.rows.e.back(), 40e6, 0, 30, pr.extent),
                             fo));
      spec.push_back(pr);
    }
  const std::string file =
      (std::filesystem::temp_directory_path() /
       ("clastic_calibration_" + std::to_string(::getpid()) + (probes ? "_fan" : "_iso") + ".h5"))
          .string();
  write_lab_record(file, load, unload, fan, spec);
  return file;
}

CalibrationSetup setup_for(const std::string& record, bool probes) {
  CalibrationSetup s;
  s.model = "mcc";
  s.fixed = {{"M", 1.1}, {"lambda", 0.25}, {"kappa", 0.03}, {"nu", 0.25}}; // starts, off the truth
  s.free = {{"lambda", 0.05, 0.6, true, ""},
            {"kappa", 0.01, 0.5, true, "lambda"},
            {"M", 0.6, 2.0, true, ""}};
  Selection sel;
  sel.stages = {"load", "unload"};
  if (probes) sel.probes = {"a", "b", "c", "d", "e", "f", "g", "h"};
  s.paths = read_lab_record(record, sel, {"test", 0, 0});
  s.forward = forward_options();
  s.optimiser.starts = 4;
  s.optimiser.threads = 2;
  s.optimiser.global_check = false;
  s.optimiser.profiles = false;
  return s;
}

/// The fan's setup with 1 % multiplicative noise from `seed` on every measured quantity.
CalibrationSetup noisy_fan(const std::string& record, unsigned seed) {
  CalibrationSetup s = setup_for(record, true);
  std::mt19937 rng(seed);
  for (auto& p : s.paths)
    add_noise(p, 0.01, rng);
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
  for (const auto& w : r.warnings)
    ADD_FAILURE() << "unexpected warning: " << w;
  std::filesystem::remove(rec);
}

// Poisson's ratio is found too when it is free: the probes' shear strains before yield carry
// G = 3 K (1 - 2 nu) / (2 (1 + nu)) with K from kappa, so a fan without noise pins nu = 0.32
// from a start at 0.25 as it pins the other three.
TEST(Calibration, RecoversPoissonsRatioFromTheFan) {
  Truth truth;
  truth.values["nu"] = 0.32;
  const std::string rec = make_record(truth.values, true);
  CalibrationSetup s = setup_for(rec, true);
  s.free.push_back({"nu", 0.05, 0.45, false, ""});
  const FitResult r = calibrate(s);
  EXPECT_LT(r.objective, 1e-10);
  ASSERT_EQ(r.names, (std::vector<std::string>{"lambda", "kappa", "M", "nu"}));
  EXPECT_NEAR(r.estimate[0], 0.2, 1e-6 * 0.2);
  EXPECT_NEAR(r.estimate[1], 0.02, 1e-6 * 0.02);
  EXPECT_NEAR(r.estimate[2], 1.25, 1e-6 * 1.25);
  EXPECT_NEAR(r.estimate[3], 0.32, 1e-6 * 0.32);
  for (const auto& w : r.warnings)
    ADD_FAILURE() << "unexpected warning: " << w;
  std::filesystem::remove(rec);
}

// Isotropic loading and unloading alone say nothing about M (q = 0 throughout: the yield
// condition at q = 0 is p = pc whatever M): reported as not identified, in words, while
// lambda and kappa are found.
TEST(Calibration, IsotropicDataAloneDoNotIdentifyM) {
  const Truth truth;
  const std::string rec = make_record(truth.values, false);
  CalibrationSetup s = setup_for(rec, false);
  s.optimiser.profiles = true;
  const FitResult r = calibrate(s);
  // Profiles: 12 points each, none below the optimum, lambda bounded on both sides.
  ASSERT_EQ(r.profiles.size(), 3u);
  for (const auto& pr : r.profiles) {
    ASSERT_EQ(pr.value.size(), 12u);
    for (double d : pr.delta)
      EXPECT_GE(d, -1e-6);
  }
  EXPECT_TRUE(r.profiles[0].bounded_below && r.profiles[0].bounded_above);
  EXPECT_NEAR(r.estimate[0], 0.2, 1e-6 * 0.2);
  EXPECT_NEAR(r.estimate[1], 0.02, 1e-6 * 0.02);
  bool said = false;
  for (const auto& w : r.warnings)
    said = said || w.rfind("M is not identified", 0) == 0;
  EXPECT_TRUE(said) << "warnings: " << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(std::isinf(r.upper[2]));
  std::filesystem::remove(rec);
}

// The committed reference record (tests/calibration/data/lab_demo.h5), converted from layout 1
// by tools/upgrade_records.py, follows layout 2 (docs/records.md): steps, stages and rows as
// int64, counts and the seed as int64 attributes.
TEST(Calibration, ReferenceLabRecordIsLayout2) {
  const RecordReader r(std::string(CLASTIC_TEST_DATA_DIR) + "/lab_demo.h5");
  EXPECT_EQ(r.layout_problems(), std::vector<std::string>{});
  EXPECT_EQ(r.attribute("/", "kind"), "lab");
  const auto step = r.integers("series/step");
  ASSERT_FALSE(step.empty());
  EXPECT_TRUE(std::is_sorted(step.begin(), step.end()));
  const auto last = r.integers("stages/last_row");
  ASSERT_EQ(last.size(), 3u);
  EXPECT_EQ(std::size_t(last.back()) + 1, step.size());
  EXPECT_EQ(r.integer_attribute("/", "sample_seed"), 7);
  EXPECT_EQ(r.integer_attribute("/", "n_grains"), 27);
  EXPECT_EQ(r.integer_attribute("/probes/a", "steps"), 12420);
}

// The README main job's DEM laboratory record (27 grains; reduced to the calibration's columns,
// every 4th row, by examples/calibration/reduce_lab_record.py) calibrates end to end from a
// YAML input: the fit lies inside its bounds with finite intervals around it, and the emitted
// material block is accepted by the element-test input as it is.
TEST(Calibration, MainJobLabRecordEndToEnd) {
  const std::string dir = CLASTIC_TEST_DATA_DIR;
  const auto in = InputFile::parse(
      "material: {model: mcc, M: 1.2, lambda: 0.1, kappa: 0.02, nu: 0.25}\n"
      "free:\n"
      "  - {name: lambda, lo: 0.005, hi: 1.0}\n"
      "  - {name: kappa, fraction_of: lambda, lo: 0.01, hi: 0.9}\n"
      "  - {name: M, lo: 0.3, hi: 2.5}\n"
      "data:\n"
      "  - {record: " +
          dir +
          "/lab_demo.h5, stages: [load, unload], probes: [a, f, g]}\n"
          "forward: {increments: 100}\n"
          "optimiser: {starts: 2, global_check: false, profiles: false, threads: 2}\n",
      "demo.yaml");
  const CalibrationInput ci = read_calibration(*in);
  ASSERT_EQ(ci.setup.paths.size(), 5u);
  const FitResult r = calibrate(ci.setup);
  ASSERT_TRUE(std::isfinite(r.objective));
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    EXPECT_TRUE(std::isfinite(r.lower[i]) && std::isfinite(r.upper[i])) << r.names[i];
    EXPECT_LT(r.lower[i], r.estimate[i]) << r.names[i];
    EXPECT_GT(r.upper[i], r.estimate[i]) << r.names[i];
  }
  EXPECT_GT(r.estimate[2], 0.8); // M of a granular soil, far from the bounds
  EXPECT_LT(r.estimate[2], 2.0);
  for (const auto& w : r.warnings)
    ADD_FAILURE() << "unexpected warning: " << w;
  const std::string mat = fitted_material_yaml(ci, r);
  const auto et = InputFile::parse(mat + "initial: {p0: 1.0e6, e0: 0.5}\n"
                                         "stages:\n  - {type: isotropic, until: p, value: 2.0e6}\n",
                                   "emitted.yaml");
  const constitutive::ElementTestSetup es = constitutive::read_element_test(*et);
  EXPECT_EQ(es.material->model(), "mcc");
  EXPECT_DOUBLE_EQ(es.values[0].real("M"), r.estimate[2]);
}

// Input errors name the file, line, key and what is allowed.
TEST(Calibration, BadInputs) {
  const std::string dir = CLASTIC_TEST_DATA_DIR;
  const std::string head = "material: {model: mcc}\n";
  const std::string data = "data:\n  - {record: " + dir + "/lab_demo.h5, stages: [load]}\n";
  const auto error_of = [](const std::string& text) {
    try {
      (void)read_calibration(*InputFile::parse(text, "cal.yaml"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const auto expect = [&](const std::string& text, const std::vector<std::string>& parts) {
    const std::string msg = error_of(text);
    ASSERT_FALSE(msg.empty()) << text;
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << p << " in: " << msg;
  };
  expect(head + "free:\n  - {name: Mx, lo: 1, hi: 2}\n" + data,
         {"cal.yaml:3", "free[0].name", "Mx", "lambda"});
  expect(head + "free:\n  - {name: M, lo: 0.5, hi: 5}\n" + data,
         {"cal.yaml:3", "free[0].hi", "outside the declared bounds", "(0, 3]"});
  expect(head + "free:\n  - {name: M, lo: 2, hi: 1}\n" + data, {"cal.yaml:3", "must be below hi"});
  expect(head + "free:\n  - {name: M, lo: 0.5, hi: 2}\ndata:\n  - {record: " + dir +
             "/lab_demo.h5, stages: [loads]}\n",
         {"cal.yaml:5", "loads", "pack, load, unload"});
  expect(head + "free:\n  - {name: M, lo: 0.5, hi: 2}\ndata:\n  - {record: " + dir +
             "/lab_demo.h5, probes: [z]}\n",
         {"cal.yaml:5", "z", "a, f, g, h"});
  expect(
      head +
          "free:\n  - {name: M, lo: 0.5, hi: 2}\ndata:\n  - {record: nowhere.h5, stages: [load]}\n",
      {"cal.yaml:5", "no such file"});
  expect(head + "free:\n  - {name: kappa, fraction_of: lambdaa, lo: 0.1, hi: 0.5}\n" + data,
         {"cal.yaml:3", "fraction_of", "lambdaa"});
}

// 1 % multiplicative noise on every measured quantity of the synthetic fan, 20 seeds: M,
// lambda and kappa within 2 % of the truth, and the 95 % intervals cover the truth in 85-99 % of
// the 60 (seed, parameter) cases.
TEST(Calibration, NoisyFanRecoversTheTruthAndIntervalsCover) {
  const Truth truth;
  const std::string rec = make_record(truth.values, true);
  const std::vector<double> t = {0.2, 0.02, 1.25};
  int covered = 0, cases = 0;
  double worst = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    CalibrationSetup s = noisy_fan(rec, seed);
    s.optimiser.starts = 1;
    s.optimiser.threads = 1;
    const FitResult r = calibrate(s);
    for (std::size_t i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(r.estimate[i] - t[i]) / t[i]);
      covered += r.lower[i] <= t[i] && t[i] <= r.upper[i];
      ++cases;
    }
  }
  std::printf("  worst relative error %.3g, coverage %d of %d\n", worst, covered, cases);
  EXPECT_LT(worst, 0.02);
  EXPECT_GE(covered, int(0.85 * cases));
  EXPECT_LE(covered, int(0.99 * cases));
  std::filesystem::remove(rec);
}

// Invariance: the same noisy observations in MPa instead of Pa (stress scales and the model's
// pressure floors with them), and with one path decimated tenfold (its weight 1/sqrt(rows)
// keeps its share), move the optimum by less than 0.5 %.
TEST(Calibration, OptimumInvariantToUnitsAndDecimation) {
  const Truth truth;
  const std::string rec = make_record(truth.values, true);
  CalibrationSetup base = noisy_fan(rec, 7);
  base.optimiser.starts = 1;
  const FitResult r0 = calibrate(base);

  CalibrationSetup mpa = base;
  const double c = 1e-6;
  for (auto& p : mpa.paths) {
    p.p0 *= c, p.q0 *= c, p.p_max_before *= c;
    for (auto& x : p.rows.p)
      x *= c;
    for (auto& x : p.rows.q)
      x *= c;
  }
  mpa.scales.p *= c;
  mpa.scales.q *= c;
  mpa.fixed["p_floor"] = 1.0 * c;
  mpa.fixed["pc_floor"] = 2.0 * c;
  const FitResult r1 = calibrate(mpa);

  CalibrationSetup dec = base;
  Path& g = dec.paths[8]; // probe g
  Rows kept;
  for (std::size_t i = 0; i < g.rows.size(); i += 10) {
    kept.p.push_back(g.rows.p[i]), kept.q.push_back(g.rows.q[i]);
    kept.eps_a.push_back(g.rows.eps_a[i]), kept.eps_v.push_back(g.rows.eps_v[i]);
    kept.eps_q.push_back(g.rows.eps_q[i]), kept.e.push_back(g.rows.e[i]);
    kept.breakage.push_back(g.rows.breakage[i]);
  }
  g.rows = kept;
  const FitResult r2 = calibrate(dec);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(r1.estimate[i] - r0.estimate[i]) / r0.estimate[i], 0.005)
        << r0.names[i] << " MPa";
    EXPECT_LT(std::abs(r2.estimate[i] - r0.estimate[i]) / r0.estimate[i], 0.005)
        << r0.names[i] << " decimated";
  }
  std::filesystem::remove(rec);
}

// Twenty seeded starts on the noisy fan: at least 18 reach the same optimum (objective within
// 1e-6 relative), and the result is the same on one thread and on two.
TEST(Calibration, StartsAgreeAndThreadsDoNotChangeTheResult) {
  const Truth truth;
  const std::string rec = make_record(truth.values, true);
  CalibrationSetup s = noisy_fan(rec, 3);
  s.optimiser.starts = 20;
  s.optimiser.threads = 2;
  s.forward.increments = 40; // coarser than the data's 100: the cost of 40 starts stays a few s
  const FitResult r2 = calibrate(s);
  EXPECT_GE(r2.starts_at_optimum, 18u);
  s.optimiser.threads = 1;
  const FitResult r1 = calibrate(s);
  EXPECT_EQ(r1.estimate, r2.estimate);
  EXPECT_EQ(r1.objective, r2.objective);
  std::filesystem::remove(rec);
}

// The `contours:` section on the main job's record: the levels and basis are read, the probes'
// contours are fitted (three probes: three points a level), and /contours in the record holds
// per level the shared-M fit's pc inside its interval, with the basis and the verdict.
TEST(Calibration, ContoursSectionFitsAndRecordsTheBreakageContours) {
  const std::string dir = CLASTIC_TEST_DATA_DIR;
  const auto in =
      InputFile::parse("material: {model: mcc, M: 1.2, lambda: 0.01, kappa: 0.005, nu: 0.25}\n"
                       "free:\n  - {name: M, lo: 0.3, hi: 2.5}\n"
                       "data:\n  - {record: " +
                           dir +
                           "/lab_demo.h5, probes: [a, f, g]}\n"
                           "contours: {basis: points, levels: [0.005, 0.01]}\n"
                           "forward: {increments: 50}\n"
                           "optimiser: {starts: 1, global_check: false, profiles: false}\n",
                       "contours.yaml");
  const CalibrationInput ci = read_calibration(*in);
  ASSERT_EQ(ci.contour_levels, (std::vector<double>{0.005, 0.01}));
  EXPECT_EQ(ci.contour_basis, BreakageBasis::Points);
  const ContourComparison c = fit_contours(ci.setup.paths, ci.contour_levels, ci.contour_basis);
  ASSERT_EQ(c.points.size(), 2u);
  for (const auto& pts : c.points)
    EXPECT_EQ(pts.size(), 3u);
  const FitResult r = calibrate(ci.setup);
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("clastic_contours_" + std::to_string(::getpid()) + ".h5"))
                               .string();
  {
    RecordWriter w(file, "calibration");
    write_calibration_record(w, ci, r);
    write_contours(w, ci, r, c);
    w.commit();
  }
  const RecordReader rr(file);
  EXPECT_EQ(rr.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
  EXPECT_EQ(rr.integers("contours/evaluations").size(), 2u);
  const auto pc = rr.reals("contours/pc"), lo = rr.reals("contours/lower"),
             hi = rr.reals("contours/upper");
  ASSERT_EQ(pc.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT(lo[i], pc[i]);
    EXPECT_GT(hi[i], pc[i]);
    EXPECT_EQ(pc[i], c.shared.pc[i].value);
  }
  EXPECT_LT(pc[0], pc[1]); // more breakage, a larger ellipse
  EXPECT_EQ(rr.attribute("/contours", "basis"), "points");
  // mcc carries no breakage law: no model ellipse at the levels.
  EXPECT_TRUE(std::isnan(rr.reals("contours/model/pc")[0]));
  // Contours without probes are an input error naming the section.
  try {
    (void)read_calibration(
        *InputFile::parse("material: {model: mcc}\nfree:\n  - {name: M, lo: 0.5, hi: 2}\n"
                          "data:\n  - {record: " +
                              dir +
                              "/lab_demo.h5, stages: [load]}\n"
                              "contours: {levels: [0.01]}\n",
                          "c.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no probes"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}
