// The record and CSV of an element test: datasets present with glossary units, shapes, stage
// reports, parameters and provenance; CSV header with units and one row per step.
#include "clastic/constitutive/element_test_io.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace clastic;
using namespace clastic::constitutive;
namespace fs = std::filesystem;

namespace {

const char* input_text = R"(material: {M: 1.2, lambda: 0.2, kappa: 0.02}
initial: {p0: 1.0e6, ocr: 1.5, e0: 0.8}
stages:
  - {type: isotropic, until: p, value: 2.0e6, increments: 10}
  - {type: undrained_triaxial, until: eps_a, value: 0.02, increments: 20}
)";

struct Recorded {
  ElementTestSetup setup;
  ElementTestResult result;
  std::string path;
};

Recorded record_once() {
  static Recorded r = [] {
    Recorded x;
    const auto in = InputFile::parse(input_text, "record.yaml");
    x.setup = read_element_test(*in);
    x.result =
        run_element_test(*x.setup.material, initial_state(x.setup), x.setup.stages, x.setup.driver);
    fs::create_directories("element_record_test");
    x.path = "element_record_test/run.h5";
    RecordWriter w(x.path, "element_test");
    w.provenance(in.get(), "clastic element-test record.yaml");
    write_element_test_record(w, x.setup, x.result);
    w.commit();
    return x;
  }();
  return r;
}

} // namespace

TEST(ElementRecord, SeriesHaveGlossaryUnitsAndOneRowPerStep) {
  const Recorded x = record_once();
  ASSERT_TRUE(x.result.completed());
  const std::size_t n = x.result.steps.size();
  EXPECT_EQ(n, 1u + 10u + 20u); // initial state + increments
  RecordReader r(x.path);
  for (const auto& name : element_test_series_names(x.result)) {
    ASSERT_TRUE(r.has("series/" + name)) << name;
    EXPECT_EQ(r.shape("series/" + name), std::vector<std::size_t>{n}) << name;
  }
  EXPECT_EQ(r.attribute("/series/p", "unit"), "Pa");
  EXPECT_EQ(r.attribute("/series/u", "unit"), "Pa");
  EXPECT_EQ(r.attribute("/series/eps_v", "unit"), "-");
  EXPECT_EQ(r.attribute("/series/sigma_1", "unit"), "Pa");
  EXPECT_FALSE(r.attribute("/series/pc", "description").empty());
  EXPECT_EQ(r.shape("series/sigma"), (std::vector<std::size_t>{n, 6}));
  EXPECT_EQ(r.shape("series/eps"), (std::vector<std::size_t>{n, 6}));
  EXPECT_EQ(r.reals("series/p"), element_test_series(x.result, "p"));
  const auto stage = r.integers("series/stage");
  EXPECT_EQ(stage.front(), -1);
  EXPECT_EQ(stage.back(), 1);
}

TEST(ElementRecord, StagesParametersAndProvenance) {
  const Recorded x = record_once();
  RecordReader r(x.path);
  EXPECT_EQ(r.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
  EXPECT_EQ(r.integers("series/iterations").size(), r.integers("series/step").size());
  EXPECT_EQ(r.integer_attribute("/stages", "first_step_1"),
            std::int64_t(x.result.stages[1].first_step));
  EXPECT_EQ(r.integers("stages/stage_status"), (std::vector<std::int64_t>{0, 0}));
  EXPECT_EQ(r.attribute("/", "kind"), "element_test");
  EXPECT_EQ(r.attribute("/", "input_text"), input_text);
  EXPECT_EQ(r.attribute("/", "completed"), "true");
  EXPECT_EQ(r.attribute("/parameters", "material.M"), "1.2");
  EXPECT_EQ(r.attribute("/parameters", "initial.ocr"), "1.5");
  EXPECT_EQ(r.attribute("/parameters", "stages[1].until"), "eps_a");
  EXPECT_EQ(r.attribute("/parameters", "integrator.scheme"), "implicit"); // defaults recorded too
  EXPECT_EQ(r.attribute("/stages", "goal_1"), "eps_a change 0.02");
}

TEST(ElementRecord, PrincipalValuesAndInvariantsAgree) {
  // Triaxial states: sigma_1 axial and sigma_3 radial in compression, q = sigma_1 - sigma_3,
  // p = (sigma_1 + 2 sigma_3) / 3, eps_q = 2/3 (eps_1 - eps_3); u = p0 + dq/3 - dp undrained.
  const Recorded x = record_once();
  const auto col = [&](const char* n) { return element_test_series(x.result, n); };
  const auto p = col("p"), q = col("q"), s1 = col("sigma_1"), s3 = col("sigma_3"),
             e1 = col("eps_1"), e3 = col("eps_3"), eq = col("eps_q"), u = col("u"),
             sa = col("sigma_a");
  const std::size_t start = std::size_t(x.result.stages[1].first_step - 1);
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_NEAR(q[i], s1[i] - s3[i], 1e-9 * p[i]);
    EXPECT_NEAR(p[i], (s1[i] + 2 * s3[i]) / 3, 1e-9 * p[i]);
    if (i > start) {
      EXPECT_DOUBLE_EQ(sa[i], s1[i]);
      EXPECT_NEAR(eq[i], 2.0 / 3 * (e1[i] - e3[i]), 1e-12);
      EXPECT_NEAR(u[i], (q[i] - q[start]) / 3 - (p[i] - p[start]), 1e-9 * p[i]);
    }
  }
}

TEST(ElementRecord, CsvHasUnitsInTheHeaderAndOneRowPerStep) {
  const Recorded x = record_once();
  const std::string path = "element_record_test/run.csv";
  write_element_test_csv(path, x.result);
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("step,stage,p[Pa],q[Pa],eta,u[Pa],eps_v,eps_q,eps_a", 0), 0u) << header;
  std::size_t rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, x.result.steps.size());
  // Third column of the last row is p of the last step, printed to full precision.
  std::stringstream ss(last);
  std::string cell;
  for (int i = 0; i < 3; ++i)
    std::getline(ss, cell, ',');
  EXPECT_DOUBLE_EQ(std::stod(cell), element_test_series(x.result, "p").back());
}
