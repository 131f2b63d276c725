// Breakage Cam Clay in the FE solver: the quadrature-point history carries both internal
// variables (pc, breakage) without the solver knowing the model. The homogeneous drained
// specimen equals the element-test driver with the same registry-built material, and the record
// (series and final per cell) and the VTU cell data carry `breakage` by its glossary name.
#include "fem_test_util.hpp"

#include "clastic/constitutive/element_test.hpp"
#include "clastic/constitutive/model.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace clastic;
using namespace clastic::fem;
using namespace clastic::fem::test;
using constitutive::Vec6;

namespace {

constexpr double p0 = 1e7, ocr = 1.2, e0 = 0.5;
// Non-associated (M_yield < M) and crushing at these pressures (p_B 180 MPa: B about 6 % at
// 10 MPa).
const char* material =
    "material: {model: breakage_cam_clay, M: 1.25, M_yield: 1.0, lambda: 0.2, kappa: 0.02, "
    "nu: 0.25, p_B: 1.8e8, n_B: 0.7}\n";

double rel(const Vec6& a, const Vec6& b) {
  return (a - b).norm() / b.norm();
}

} // namespace

TEST(FemBreakage, DrainedSpecimenEqualsElementTestDriverAndRecordsBreakage) {
  const int n = 20;
  const double ea = 0.05;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("clastic_fem_breakage_{}", ::getpid());
  std::filesystem::remove_all(dir);
  const std::string yaml =
      fmt::format("mesh: {{dim: 3, degree: 1, nx: 1, ny: 1, nz: 1}}\n{}"
                  "initial_stress: {{kind: isotropic, p0: {}, ocr: {}, e0: {}}}\n"
                  "loading: {{load_factor_end: 1, load_step: {}, load_step_max: {}, growth: 1}}\n"
                  "solver: {{tolerance: 1.0e-12}}\n"
                  "output: {{directory: '{}', basename: run, vtu_every: {}}}\n"
                  "boundary:\n"
                  "  - {{face: x0, kind: displacement, component: x}}\n"
                  "  - {{face: y0, kind: displacement, component: y}}\n"
                  "  - {{face: z0, kind: displacement, component: z}}\n"
                  "  - {{face: x1, kind: displacement, component: x, rate: {}}}\n"
                  "  - {{face: y1, kind: pressure, value: {}}}\n"
                  "  - {{face: z1, kind: pressure, value: {}}}\n",
                  material, p0, ocr, e0, 1.0 / n, 1.0 / n, dir.string(), n, -ea, p0, p0);
  const auto rep = run_yaml(yaml, MPI_COMM_WORLD, true);
  ASSERT_EQ(rep.status, RunStatus::Completed) << rep.message;
  ASSERT_EQ(rep.internal_names, (std::vector<std::string>{"pc", "breakage"}));

  // The same material through the registry, at one point, under the same mixed conditions.
  const auto in = InputFile::parse(material, "material.yaml");
  const constitutive::MaterialPtr mat =
      constitutive::build_material(constitutive::read_material(in->root().child("material")));
  Vec6 s0 = Vec6::Zero();
  s0.head<3>().setConstant(p0);
  const auto initial = mat->state_from_stress(s0, ocr, e0);
  constitutive::DriverOptions dopt;
  dopt.tolerance = 1e-12;
  const auto ref = constitutive::run_element_test(
      *mat, initial, {constitutive::drained_triaxial_stage(constitutive::Target::EpsA, ea, n)},
      dopt);
  ASSERT_TRUE(ref.completed());
  ASSERT_EQ(ref.steps.size(), rep.steps.size());
  for (std::size_t i = 1; i < ref.steps.size(); ++i) {
    EXPECT_LT(rel(rep.steps[i].stress, ref.steps[i].sigma), 1e-8) << "step " << i;
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(rep.steps[i].internal[k], ref.steps[i].internal[k],
                  1e-8 * ref.steps[i].internal[k])
          << "step " << i << " internal " << k;
  }
  const double B0 = initial.internal[1], B1 = rep.steps.back().internal[1];
  EXPECT_GT(B1, B0 + 0.005) << "the grains crush as pc grows";

  const RecordReader r((dir / "run.h5").string());
  EXPECT_EQ(r.reals("series/breakage").size(), rep.steps.size());
  EXPECT_DOUBLE_EQ(r.reals("series/breakage").back(), B1);
  ASSERT_EQ(r.reals("final/breakage").size(), 1u);
  EXPECT_NEAR(r.reals("final/breakage")[0], B1, 1e-12);
  // The VTU of the last step names the cell field.
  bool found = false;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".vtu") continue;
    std::ifstream f(e.path());
    std::stringstream ss;
    ss << f.rdbuf();
    found = found || ss.str().find("Name=\"breakage\"") != std::string::npos;
  }
  EXPECT_TRUE(found) << "no VTU with a breakage field in " << dir;
  std::filesystem::remove_all(dir);
}
