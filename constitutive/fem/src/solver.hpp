// The quasi-static small-strain solver (internal header: deal.II inside). Its members are
// defined in three translation units, one idea each, instantiated for dim = 2 and 3:
//   solver_assembly.cpp  set-up, constraints, residual and consistent tangent at a trial state
//   solver_newton.cpp    load stepping with cut-back and growth, Newton with line search
//   solver_output.cpp    step records (curves, averages), VTU/PVTU, HDF5 record
// The structure follows deal.II's step-42 (parallel elastoplastic Newton with line search) and
// step-18 (quadrature-point history), with the material law behind the pure step function of
// the constitutive module.
//
// Sign convention: deal.II works tension positive; the constitutive module compression positive.
// The conversion happens in exactly one place, PointData's use in evaluate(): the strain
// increment handed to the law is -eps(du) and the stress it returns enters the balance as
// -sigma. The tangent d sigma / d eps is the same in both conventions.
#pragma once

#include "clastic/fem/point_law.hpp"
#include "clastic/fem/run.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/quadrature_point_data.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace clastic::fem {

/// History at one quadrature point: the committed state (start of the load step) and the
/// trial state of the current Newton iterate. Trial states are recomputed from the committed
/// ones at every evaluation, so a cut-back needs no undo: the committed state is untouched
/// until commit() after global convergence.
struct PointData {
  constitutive::MaterialState committed, trial;
  constitutive::Mat6 tangent_committed = constitutive::Mat6::Zero();
  constitutive::Mat6 tangent_trial = constitutive::Mat6::Zero();
  bool plastic_committed = false, plastic_trial = false;
  int iterations_committed = 0, iterations_trial = 0;
};

/// Voigt vector (xx yy zz yz xz xy, engineering shear) of a deal.II symmetric strain tensor.
/// In 2-D the out-of-plane components are zero (plane strain) except zz = `hoop`, the hoop
/// strain u_r / r of an axisymmetric problem (x = r).
template <int dim>
constitutive::Vec6 voigt(const dealii::SymmetricTensor<2, dim>& t, double hoop = 0) {
  constitutive::Vec6 v = constitutive::Vec6::Zero();
  if constexpr (dim == 3) {
    v << t[0][0], t[1][1], t[2][2], 2 * t[1][2], 2 * t[0][2], 2 * t[0][1];
  } else {
    v << t[0][0], t[1][1], hoop, 0, 0, 2 * t[0][1];
  }
  return v;
}

/// Integration weight at point q: JxW, times 2 pi r in axisymmetry (the integral over the
/// full circle of the ring through the point). Needs update_quadrature_points when axisymmetric.
template <int dim>
double weight(const dealii::FEValuesBase<dim>& fv, unsigned q, bool axisymmetric) {
  return axisymmetric ? fv.JxW(q) * 2 * std::numbers::pi * fv.quadrature_point(q)[0] : fv.JxW(q);
}

/// A stress-path control as linear weights: g = a . sigma + b . eps (compression positive).
struct ControlWeights {
  constitutive::Vec6 a = constitutive::Vec6::Zero(), b = constitutive::Vec6::Zero();
  bool on_stress = true; ///< scale of the condition: ||sigma|| (stress) or 1 (strain)
};
ControlWeights control_weights(const ControlConfig& c);

/// Result of one global evaluation (reduced over all ranks).
struct Evaluation {
  bool ok = true;        ///< every point returned Ok
  double cut_factor = 1; ///< smallest factor requested by a point (Cut)
  std::string reason;    ///< a point's reason (rank-local text of the first failure)
  double residual = 0;   ///< ||R|| over the free degrees of freedom [N]
  double scale = 0;      ///< max(||f_int||, ||f_ext||) over all degrees of freedom [N]
  constitutive::Vec6 avg_sigma = constitutive::Vec6::Zero(); ///< volume average [Pa]
  constitutive::Vec6 avg_deps = constitutive::Vec6::Zero();  ///< of the increment
  std::vector<double> control; ///< residual c_k of each control condition [Pa or -]
  double merit = 0; ///< sqrt(||R||^2 + sum (scale c_k / cscale_k)^2) [N]: Newton's measure
};

/// Face name -> boundary id, and each face's outward unit normal when it is planar.
struct FaceInfo {
  dealii::types::boundary_id id;
  int normal_axis = -1; ///< -1: curved
  double normal_sign = 0;
};

template <int dim>
void make_mesh(const MeshConfig& cfg, dealii::parallel::distributed::Triangulation<dim>& tria,
               std::map<std::string, FaceInfo>& faces);

template <int dim> class Solver {
public:
  Solver(const FemConfig& cfg, MPI_Comm comm, const Log& log);
  FemReport run(const InputFile* input, const std::vector<const ParamValues*>& parameters,
                const std::string& command_line);

private:
  using Vector = dealii::TrilinosWrappers::MPI::Vector;
  using CellIt = typename dealii::Triangulation<dim>::cell_iterator;

  // --- solver_assembly.cpp
  void setup();
  void make_constraints(double t_from, double t_to, dealii::AffineConstraints<double>& inhom,
                        dealii::AffineConstraints<double>& hom) const;
  void initialise_history();
  /// Evaluate the law at every point for the displacement increment `du` (ghosted) from the
  /// committed state (predictor: committed stress and tangent, no law call), and assemble the
  /// tangent and the condensed residual with `constraints`, external load at pseudo-time `t`.
  Evaluation evaluate(const Vector& du_ghosted, bool predictor, double t,
                      const dealii::AffineConstraints<double>& constraints);
  void commit();

  // --- solver_newton.cpp
  /// One load step t -> t + dt; true on convergence (then u_ holds the new solution).
  bool newton_step(double t, double dt, StepRecord& rec, double& cut_factor, std::string& why);
  bool solve_linear(Vector& x, const Vector& b); ///< false when the Krylov solver fails
  /// The Newton update of displacements and control pressures for the assembled system: the
  /// bordered system [K -F; h^T 0] [du; dl] = [R; -c] solved by block elimination with
  /// 1 + n_controls solves of K (docs/fem.md). `cons` distributes du (inhomogeneous in the
  /// predictor), `hom` the homogeneous parts. False when a linear solve fails.
  bool solve_update(const Evaluation& ev, const dealii::AffineConstraints<double>& cons,
                    const dealii::AffineConstraints<double>& hom, Vector& du,
                    std::vector<double>& dlambda);

  // --- solver_output.cpp
  StepRecord measure(double t) const;
  void write_vtu(int step, double t);
  void write_record(const FemReport& rep, const InputFile* input,
                    const std::vector<const ParamValues*>& parameters,
                    const std::string& command_line);

  const FemConfig& cfg_;
  MPI_Comm comm_;
  const Log& log_;
  bool rank0_;
  PointLaw law_;

  dealii::parallel::distributed::Triangulation<dim> tria_;
  std::map<std::string, FaceInfo> faces_;
  dealii::FESystem<dim> fe_;
  dealii::MappingQ<dim> mapping_;
  dealii::QGauss<dim> quadrature_;
  dealii::QGauss<dim - 1> face_quadrature_;
  dealii::DoFHandler<dim> dof_handler_;
  dealii::IndexSet owned_, relevant_;

  dealii::TrilinosWrappers::SparseMatrix matrix_;
  Vector rhs_;    ///< condensed residual f_ext - f_int (owned)
  Vector f_int_;  ///< internal force incl. reactions, unconstrained (owned)
  Vector f_body_; ///< consistent nodal body force (gravity), unconstrained (owned)
  Vector u_n_;    ///< committed displacement (owned)
  Vector u_;      ///< current iterate (owned)
  dealii::CellDataStorage<CellIt, PointData> history_;

  // Stress-path controls: the unit-pressure load of each (condensed), the gradient h_k of its
  // condition at the last evaluation, its pressure (trial and committed) and g(t = 0).
  std::vector<ControlWeights> control_w_;
  std::vector<Vector> control_load_, control_grad_;
  std::vector<double> lambda_, lambda_n_, g0_;
  constitutive::Vec6 eps_avg_n_ = constitutive::Vec6::Zero();     ///< committed avg strain
  constitutive::Vec6 eps_avg_trial_ = constitutive::Vec6::Zero(); ///< at the last evaluation

  // AMG reuse (solver.amg_rebuild).
  std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg_;
  bool matrix_fresh_ = true; ///< assembled since the last AMG build
  bool step_start_ = true;   ///< the next solve is a load step's first
  unsigned amg_ref_iterations_ = 0;
  long n_linear_solves_ = 0, n_krylov_ = 0, n_amg_builds_ = 0;
  double amg_seconds_ = 0;

  std::vector<std::pair<double, std::string>> pvd_;
  double assembly_seconds_ = 0, solve_seconds_ = 0;
  long n_assemblies_ = 0;
};

} // namespace clastic::fem
