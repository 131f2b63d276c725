// One rank against two: the same problem solved on MPI_COMM_SELF (each rank alone) and on
// MPI_COMM_WORLD (distributed over the ranks, run under mpirun -np 2) must agree to the solver
// tolerance. The problem is a plane-strain footing on MCC (plasticity, cut-backs possible, a
// distributed AMG-GMRES solve), small enough for seconds; and a stress-path control.
#include "fem_test_util.hpp"

#include "clastic/fem/environment.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace clastic::fem;
using namespace clastic::fem::test;

namespace {

const char* footing = R"(
mesh: {dim: 2, degree: 2, shape: footing, lx: 4, ly: 3, nx: 8, ny: 6, footing_half_width: 0.5}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}
initial_stress: {kind: geostatic, unit_weight: 1.0e4, surcharge: 2.0e4, k0: 0.6, ocr: 1.5, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.25, load_step_max: 0.25}
solver: {tolerance: 1.0e-11}
output: {monitor_face: footing}
boundary:
  - {face: x0, kind: displacement, component: x}
  - {face: x1, kind: displacement, component: x}
  - {face: y0, kind: displacement, component: y}
  - {face: y0, kind: displacement, component: x}
  - {face: footing, kind: displacement, component: y, rate: -0.01}
  - {face: footing, kind: displacement, component: x}
  - {face: surface, kind: pressure, value: 2.0e4}
)";

} // namespace

TEST(FemMpi, OneRankEqualsTwoRanks) {
  ASSERT_EQ(MpiSession::size(), 2) << "run under mpirun -np 2";
  const auto serial = run_yaml(footing, MPI_COMM_SELF);
  const auto parallel = run_yaml(footing, MPI_COMM_WORLD);
  ASSERT_EQ(serial.status, RunStatus::Completed) << serial.message;
  ASSERT_EQ(parallel.status, RunStatus::Completed) << parallel.message;
  EXPECT_EQ(parallel.n_ranks, 2);
  EXPECT_EQ(serial.n_dofs, parallel.n_dofs);
  ASSERT_EQ(serial.steps.size(), parallel.steps.size());
  // The Newton tolerance is 1e-11 relative to the force scale: displacements and loads agree
  // to about that times the condition of the tangent; 1e-7 relative leaves a wide margin while
  // catching any partition-dependent assembly (which would differ at O(1)).
  for (std::size_t i = 0; i < serial.steps.size(); ++i) {
    const auto &a = serial.steps[i], &b = parallel.steps[i];
    EXPECT_DOUBLE_EQ(a.load_factor, b.load_factor);
    EXPECT_NEAR(a.load, b.load, 1e-7 * std::abs(a.load) + 1e-9);
    EXPECT_NEAR(a.u_l2, b.u_l2, 1e-7 * a.u_l2 + 1e-15);
    EXPECT_NEAR(a.yielded_fraction, b.yielded_fraction, 1e-12);
    EXPECT_NEAR(a.internal[0], b.internal[0], 1e-7 * a.internal[0]);
  }
  EXPECT_GT(serial.steps.back().yielded_fraction, 0.0) << "the footing should yield the soil";
}

// The bordered Newton of a stress-path control (its load vector, condition gradient and the
// reductions of the volume averages) on a distributed axisymmetric cylinder: dq/dp = 1.5 from
// p0, 4 x 4 Q2 cells split over the ranks.
TEST(FemMpi, ControlOneRankEqualsTwoRanks) {
  ASSERT_EQ(MpiSession::size(), 2) << "run under mpirun -np 2";
  const char* cylinder = R"(
mesh: {dim: 2, axisymmetric: true, degree: 2, nx: 4, ny: 4}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}
initial_stress: {kind: isotropic, p0: 1.0e5, ocr: 1.5, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.1, load_step_max: 0.1, growth: 1}
solver: {tolerance: 1.0e-11}
output: {monitor_face: y1}
boundary:
  - {face: x0, kind: displacement, component: x}
  - {face: y0, kind: displacement, component: y}
  - {face: y1, kind: displacement, component: y, rate: -0.05}
controls:
  - {faces: [x1], hold: path, slope: 1.5, axial: y, pressure0: 1.0e5}
)";
  const auto serial = run_yaml(cylinder, MPI_COMM_SELF);
  const auto parallel = run_yaml(cylinder, MPI_COMM_WORLD);
  ASSERT_EQ(serial.status, RunStatus::Completed) << serial.message;
  ASSERT_EQ(parallel.status, RunStatus::Completed) << parallel.message;
  ASSERT_EQ(serial.steps.size(), parallel.steps.size());
  // 1e-7 relative as above (Newton 1e-11).
  for (std::size_t i = 1; i < serial.steps.size(); ++i) {
    const auto &a = serial.steps[i], &b = parallel.steps[i];
    EXPECT_NEAR(a.load, b.load, 1e-7 * std::abs(a.load));
    EXPECT_NEAR(a.control_pressure.at(0), b.control_pressure.at(0), 1e-7 * a.control_pressure[0]);
    EXPECT_NEAR(a.internal[0], b.internal[0], 1e-7 * a.internal[0]);
  }
  EXPECT_GT(serial.steps.back().yielded_fraction, 0.99);
}
