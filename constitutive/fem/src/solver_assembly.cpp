// Set-up, boundary constraints, and the one assembly loop: material law at every quadrature
// point, internal force, consistent tangent and external load.
//
// Balance (small strain, quasi-static), in deal.II's tension-positive convention:
//   R_i(u) = f_ext,i - f_int,i,   f_int,i = int_V B_i : sigma dV,
//   f_ext,i = int_V N_i b dV + int_Gt N_i t dA,   K_ij = int_V B_i : C : B_j dV,
// with C = d sigma / d eps the consistent tangent returned by the law (Simo & Taylor 1985), so
// that Newton converges quadratically near the solution.
#include "solver.hpp"

#include "clastic/core/error.hpp"

#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace clastic::fem {

using namespace dealii;
using constitutive::Mat6;
using constitutive::Vec6;

namespace {

/// Voigt vector (xx yy zz yz xz xy, engineering shear) of a deal.II symmetric tensor. In 2-D
/// (plane strain) the out-of-plane components are zero.
template <int dim>
Vec6 voigt(const SymmetricTensor<2, dim>& t) {
  Vec6 v = Vec6::Zero();
  if constexpr (dim == 3) {
    v << t[0][0], t[1][1], t[2][2], 2 * t[1][2], 2 * t[0][2], 2 * t[0][1];
  } else {
    v << t[0][0], t[1][1], 0, 0, 0, 2 * t[0][1];
  }
  return v;
}

} // namespace

template <int dim>
Solver<dim>::Solver(const FemConfig& cfg, MPI_Comm comm, const Log& log)
    : cfg_(cfg), comm_(comm), log_(log), rank0_(Utilities::MPI::this_mpi_process(comm) == 0),
      law_(cfg.material), tria_(comm), fe_(FE_Q<dim>(cfg.mesh.degree), dim),
      mapping_(cfg.mesh.degree), quadrature_(cfg.mesh.degree + 1),
      face_quadrature_(cfg.mesh.degree + 1), dof_handler_(tria_) {}

template <int dim>
void Solver<dim>::setup() {
  make_mesh<dim>(cfg_.mesh, tria_, faces_);
  dof_handler_.distribute_dofs(fe_);
  owned_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, relevant_);

  // Two boundary conditions fighting over one degree of freedom are an input error.
  for (std::size_t i = 0; i < cfg_.boundary.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const auto &a = cfg_.boundary[i], &b = cfg_.boundary[j];
      const bool both_vector = a.kind != BcKind::Pressure && b.kind != BcKind::Pressure;
      if (a.face == b.face && both_vector && a.component == b.component)
        throw InputError(a.where, "boundary", a.face,
                         fmt::format("a second condition on component {} of face {}",
                                     "xyz"[a.component], a.face),
                         "one condition per face and component (first at " + b.where.str() + ")");
    }

  AffineConstraints<double> inhom, hom;
  make_constraints(0, 0, inhom, hom);
  TrilinosWrappers::SparsityPattern sp(owned_, owned_, relevant_, comm_);
  DoFTools::make_sparsity_pattern(dof_handler_, sp, hom, false,
                                  Utilities::MPI::this_mpi_process(comm_));
  sp.compress();
  matrix_.reinit(sp);
  rhs_.reinit(owned_, comm_);
  f_int_.reinit(owned_, comm_);
  u_n_.reinit(owned_, comm_);
  u_.reinit(owned_, comm_);
  initialise_history();
}

template <int dim>
void Solver<dim>::make_constraints(double t_from, double t_to, AffineConstraints<double>& inhom,
                                   AffineConstraints<double>& hom) const {
  // The Newton predictor carries the prescribed increment g(t_to) - g(t_from) (inhomogeneous);
  // corrections keep it (homogeneous). The committed solution already satisfies g(t_from).
  inhom.clear();
  inhom.reinit(relevant_);
  hom.clear();
  hom.reinit(relevant_);
  for (const auto& bc : cfg_.boundary) {
    if (bc.kind != BcKind::Displacement) continue;
    const auto id = faces_.at(bc.face).id;
    ComponentMask mask(dim, false);
    mask.set(static_cast<unsigned>(bc.component), true);
    const Functions::ConstantFunction<dim> inc(bc.at(t_to) - bc.at(t_from), dim);
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, id, inc, inhom, mask);
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, id,
                                             Functions::ZeroFunction<dim>(dim), hom, mask);
  }
  inhom.close();
  hom.close();
}

template <int dim>
void Solver<dim>::initialise_history() {
  FEValues<dim> fv(mapping_, fe_, quadrature_, update_quadrature_points);
  const int top = dim - 1;
  const double top_level = cfg_.mesh.size[top];
  const auto& init = cfg_.initial;
  for (const auto& cell : tria_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    history_.initialize(cell, quadrature_.size());
    fv.reinit(cell);
    auto data = history_.get_data(cell);
    for (unsigned q = 0; q < quadrature_.size(); ++q) {
      Vec6 s = Vec6::Zero(); // compression positive
      if (init.kind == InitialStress::Isotropic) {
        s.head<3>().setConstant(init.p0);
      } else if (init.kind == InitialStress::Geostatic) {
        // sigma_v = surcharge + gamma (top - z), sigma_h = K0 sigma_v (in-plane and, in plane
        // strain, out of plane).
        const double sv =
            init.surcharge + init.unit_weight * (top_level - fv.quadrature_point(q)[top]);
        s.head<3>().setConstant(init.k0 * sv);
        s[top] = sv;
      }
      auto& pd = *data[q];
      pd.committed = law_.initial_state(s, init);
      pd.trial = pd.committed;
      pd.tangent_committed = law_.elastic_tangent(pd.committed);
      pd.tangent_trial = pd.tangent_committed;
    }
  }
}

template <int dim>
Evaluation Solver<dim>::evaluate(const Vector& du, bool predictor, double t,
                                 const AffineConstraints<double>& constraints) {
  const auto start = std::chrono::steady_clock::now();
  matrix_ = 0;
  rhs_ = 0;
  f_int_ = 0;
  Vector f_ext(owned_, comm_);

  FEValues<dim> fv(mapping_, fe_, quadrature_,
                   update_values | update_gradients | update_JxW_values);
  FEFaceValues<dim> ffv(mapping_, fe_, face_quadrature_,
                        update_values | update_normal_vectors | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  const unsigned n_dofs = fe_.n_dofs_per_cell(), n_q = quadrature_.size();
  FullMatrix<double> k_cell(n_dofs, n_dofs);
  dealii::Vector<double> r_cell(n_dofs), fint_cell(n_dofs), fext_cell(n_dofs);
  std::vector<types::global_dof_index> dofs(n_dofs);
  std::vector<SymmetricTensor<2, dim>> grad_du(n_q);
  std::vector<Vec6> B(n_dofs), CB(n_dofs);
  Tensor<1, dim> body;
  body[dim - 1] = -cfg_.initial.unit_weight; // gravity along -y (2-D) or -z (3-D)
  const bool has_body = cfg_.initial.unit_weight > 0;

  Evaluation ev;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    k_cell = 0;
    fint_cell = 0;
    fext_cell = 0;
    if (!predictor) fv[disp].get_function_symmetric_gradients(du, grad_du);
    auto data = history_.get_data(CellIt(cell));
    for (unsigned q = 0; q < n_q; ++q) {
      PointData& pd = *data[q];
      const Mat6* C = &pd.tangent_committed;
      const Vec6* sigma = &pd.committed.stress;
      if (!predictor) {
        // The one place where signs change: the law sees compression-positive strain.
        const Vec6 d_eps = -voigt<dim>(grad_du[q]);
        const auto res = law_.step(pd.committed, d_eps);
        if (res.status != constitutive::StepStatus::Ok) {
          if (ev.ok) ev.reason = res.reason;
          ev.ok = false;
          ev.cut_factor = std::min(ev.cut_factor, res.status == constitutive::StepStatus::Cut
                                                      ? res.cut_factor
                                                      : cfg_.loading.cut);
          continue;
        }
        pd.trial = res.state;
        pd.tangent_trial = res.tangent;
        pd.plastic_trial = res.plastic;
        pd.iterations_trial = res.iterations;
        C = &pd.tangent_trial;
        sigma = &pd.trial.stress;
      }
      const double jxw = fv.JxW(q);
      for (unsigned i = 0; i < n_dofs; ++i) B[i] = voigt<dim>(fv[disp].symmetric_gradient(i, q));
      // f_int with the tension-positive stress -sigma; K with C unchanged (two sign flips).
      for (unsigned i = 0; i < n_dofs; ++i) fint_cell(i) -= B[i].dot(*sigma) * jxw;
      for (unsigned j = 0; j < n_dofs; ++j) CB[j] = (*C) * B[j];
      for (unsigned i = 0; i < n_dofs; ++i)
        for (unsigned j = 0; j < n_dofs; ++j) k_cell(i, j) += B[i].dot(CB[j]) * jxw;
      if (has_body)
        for (unsigned i = 0; i < n_dofs; ++i) fext_cell(i) += fv[disp].value(i, q) * body * jxw;
    }
    // Tractions: pressure acts against the outward normal (compression positive).
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary()) continue;
      const auto id = cell->face(f)->boundary_id();
      bool reinit = false;
      for (const auto& bc : cfg_.boundary) {
        if (bc.kind == BcKind::Displacement || faces_.at(bc.face).id != id) continue;
        if (!reinit) ffv.reinit(cell, f), reinit = true;
        const double value = bc.at(t);
        for (unsigned q = 0; q < face_quadrature_.size(); ++q) {
          Tensor<1, dim> tr;
          if (bc.kind == BcKind::Pressure)
            tr = -value * ffv.normal_vector(q);
          else
            tr[bc.component] = value;
          for (unsigned i = 0; i < n_dofs; ++i)
            fext_cell(i) += ffv[disp].value(i, q) * tr * ffv.JxW(q);
        }
      }
    }
    for (unsigned i = 0; i < n_dofs; ++i) r_cell(i) = fext_cell(i) - fint_cell(i);
    cell->get_dof_indices(dofs);
    constraints.distribute_local_to_global(k_cell, r_cell, dofs, matrix_, rhs_);
    f_int_.add(dofs, fint_cell);
    f_ext.add(dofs, fext_cell);
  }
  matrix_.compress(VectorOperation::add);
  rhs_.compress(VectorOperation::add);
  f_int_.compress(VectorOperation::add);
  f_ext.compress(VectorOperation::add);

  // Every rank must agree whether the evaluation is usable.
  ev.ok = Utilities::MPI::min(ev.ok ? 1 : 0, comm_) == 1;
  ev.cut_factor = Utilities::MPI::min(ev.cut_factor, comm_);
  if (!ev.ok && ev.reason.empty()) ev.reason = "a quadrature point on another rank";
  ev.residual = rhs_.l2_norm();
  ev.scale = std::max(f_int_.l2_norm(), f_ext.l2_norm());
  if (ev.ok && !std::isfinite(ev.residual)) {
    ev.ok = false;
    ev.reason = "non-finite residual";
    ev.cut_factor = cfg_.loading.cut;
  }
  ++n_assemblies_;
  assembly_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ev;
}

template <int dim>
void Solver<dim>::commit() {
  for (const auto& cell : tria_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (auto& pd : history_.get_data(cell)) {
      pd->committed = pd->trial;
      pd->tangent_committed = pd->tangent_trial;
      pd->plastic_committed = pd->plastic_trial;
      pd->iterations_committed = pd->iterations_trial;
    }
  }
  u_n_ = u_;
}

template class Solver<2>;
template class Solver<3>;

} // namespace clastic::fem
