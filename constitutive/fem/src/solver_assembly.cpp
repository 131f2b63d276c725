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

#include <array>
#include <chrono>
#include <cmath>

namespace clastic::fem {

using namespace dealii;
using constitutive::Mat6;
using constitutive::Vec6;

// The element-test driver's conditions (element_test_stages.cpp) as weights on the volume-
// averaged stress and strain: p = tr(sigma) / 3, q = sigma_a - (sigma_l1 + sigma_l2) / 2,
// eps_v = tr(eps), and q - k p for the straight path dq/dp = k.
ControlWeights control_weights(const ControlConfig& c) {
  ControlWeights w;
  Vec6 wp = Vec6::Zero(), wq = Vec6::Zero();
  wp.head<3>().setConstant(1.0 / 3.0);
  wq.head<3>().setConstant(-0.5);
  wq[c.axial] = 1;
  switch (c.hold) {
  case ControlHold::P:
    w.a = wp;
    break;
  case ControlHold::Q:
    w.a = wq;
    break;
  case ControlHold::Path:
    w.a = wq - c.slope * wp;
    break;
  case ControlHold::EpsV:
    w.b.head<3>().setConstant(1.0);
    w.on_stress = false;
    break;
  }
  return w;
}

template <int dim>
Solver<dim>::Solver(const FemConfig& cfg, MPI_Comm comm, const Log& log)
    : cfg_(cfg), comm_(comm), log_(log), rank0_(Utilities::MPI::this_mpi_process(comm) == 0),
      law_(cfg.material), tria_(comm), fe_(FE_Q<dim>(cfg.mesh.degree), dim),
      mapping_(cfg.mesh.degree), quadrature_(cfg.mesh.degree + 1),
      face_quadrature_(cfg.mesh.degree + 1), dof_handler_(tria_) {}

template <int dim> void Solver<dim>::setup() {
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

  // Each control's load: a unit pressure on its faces (traction -n), condensed with the
  // homogeneous constraints (zero on prescribed degrees of freedom), as the column F_k of the
  // bordered system; its magnitude lambda_k is the unknown pressure.
  const bool axi = cfg_.mesh.axisymmetric;
  const unsigned n_dofs_cell = fe_.n_dofs_per_cell();
  FEFaceValues<dim> ffv(mapping_, fe_, face_quadrature_,
                        update_values | update_normal_vectors | update_JxW_values |
                            update_quadrature_points);
  const FEValuesExtractors::Vector disp(0);
  std::vector<types::global_dof_index> dofs(n_dofs_cell);
  dealii::Vector<double> f_cell(n_dofs_cell);
  control_w_.clear();
  control_load_.clear();
  control_grad_.clear();
  lambda_.clear();
  for (const auto& c : cfg_.controls) {
    control_w_.push_back(control_weights(c));
    lambda_.push_back(c.pressure0);
    Vector f(owned_, comm_);
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      for (const auto fi : cell->face_indices()) {
        if (!cell->face(fi)->at_boundary()) continue;
        bool mine = false;
        for (const auto& name : c.faces)
          mine = mine || faces_.at(name).id == cell->face(fi)->boundary_id();
        if (!mine) continue;
        ffv.reinit(cell, fi);
        f_cell = 0;
        for (unsigned q = 0; q < face_quadrature_.size(); ++q)
          for (unsigned i = 0; i < n_dofs_cell; ++i)
            f_cell(i) -= ffv[disp].value(i, q) * ffv.normal_vector(q) * weight(ffv, q, axi);
        cell->get_dof_indices(dofs);
        hom.distribute_local_to_global(f_cell, dofs, f);
      }
    }
    f.compress(VectorOperation::add);
    // A pressure on faces whose normal displacement is prescribed does no work: its magnitude
    // could not be found (h^T W = 0).
    if (!(f.l2_norm() > 0))
      throw InputError(c.where, "controls.faces", c.faces.front(),
                       "the control's pressure does no work: the normal displacement of its "
                       "faces is prescribed",
                       "faces whose normal displacement is free");
    control_load_.push_back(f);
    control_grad_.emplace_back(owned_, comm_);
  }
  lambda_n_ = lambda_;
  g0_.assign(cfg_.controls.size(), 0.0);

  f_int_.reinit(owned_, comm_);
  f_body_.reinit(owned_, comm_);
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

template <int dim> void Solver<dim>::initialise_history() {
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
  f_body_ = 0;
  Vector f_ext(owned_, comm_);

  const bool axi = cfg_.mesh.axisymmetric;
  FEValues<dim> fv(mapping_, fe_, quadrature_,
                   update_values | update_gradients | update_JxW_values | update_quadrature_points);
  FEFaceValues<dim> ffv(mapping_, fe_, face_quadrature_,
                        update_values | update_normal_vectors | update_JxW_values |
                            update_quadrature_points);
  const FEValuesExtractors::Vector disp(0);
  const unsigned n_dofs = fe_.n_dofs_per_cell(), n_q = quadrature_.size();
  FullMatrix<double> k_cell(n_dofs, n_dofs);
  dealii::Vector<double> r_cell(n_dofs), fint_cell(n_dofs), fext_cell(n_dofs), fbody_cell(n_dofs);
  std::vector<types::global_dof_index> dofs(n_dofs);
  std::vector<SymmetricTensor<2, dim>> grad_du(n_q);
  std::vector<Tensor<1, dim>> du_q(n_q);
  std::vector<Vec6> B(n_dofs), CB(n_dofs);
  // Controls: d(avg sigma)/du and d(avg eps)/du enter h_k = -(C^T a_k + b_k) . B_i / V.
  const std::size_t n_c = cfg_.controls.size();
  std::vector<dealii::Vector<double>> h_cell(n_c, dealii::Vector<double>(n_dofs));
  std::vector<Vec6> ca(n_c);
  for (auto& h : control_grad_)
    h = 0;
  // [volume, sigma (6), d_eps (6)] over the body, for the controls and their scales
  std::array<double, 13> avg{};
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
    fbody_cell = 0;
    for (auto& h : h_cell)
      h = 0;
    if (!predictor) {
      fv[disp].get_function_symmetric_gradients(du, grad_du);
      if (axi) fv[disp].get_function_values(du, du_q);
    }
    auto data = history_.get_data(CellIt(cell));
    for (unsigned q = 0; q < n_q; ++q) {
      PointData& pd = *data[q];
      const Mat6* C = &pd.tangent_committed;
      const Vec6* sigma = &pd.committed.stress;
      const double r = fv.quadrature_point(q)[0]; // the radius in axisymmetry
      Vec6 d_eps = Vec6::Zero();
      if (!predictor) {
        // The one place where signs change: the law sees compression-positive strain.
        d_eps = -voigt<dim>(grad_du[q], axi ? du_q[q][0] / r : 0.0);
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
      const double jxw = weight(fv, q, axi);
      for (unsigned i = 0; i < n_dofs; ++i)
        B[i] =
            voigt<dim>(fv[disp].symmetric_gradient(i, q), axi ? fv[disp].value(i, q)[0] / r : 0.0);
      avg[0] += jxw;
      for (int k = 0; k < 6; ++k)
        avg[1 + k] += (*sigma)[k] * jxw, avg[7 + k] += d_eps[k] * jxw;
      for (std::size_t k = 0; k < n_c; ++k) {
        ca[k] = C->transpose() * control_w_[k].a + control_w_[k].b;
        for (unsigned i = 0; i < n_dofs; ++i)
          h_cell[k](i) -= B[i].dot(ca[k]) * jxw;
      }
      // f_int with the tension-positive stress -sigma; K with C unchanged (two sign flips).
      for (unsigned i = 0; i < n_dofs; ++i)
        fint_cell(i) -= B[i].dot(*sigma) * jxw;
      for (unsigned j = 0; j < n_dofs; ++j)
        CB[j] = (*C) * B[j];
      for (unsigned i = 0; i < n_dofs; ++i)
        for (unsigned j = 0; j < n_dofs; ++j)
          k_cell(i, j) += B[i].dot(CB[j]) * jxw;
      if (has_body)
        for (unsigned i = 0; i < n_dofs; ++i)
          fbody_cell(i) += fv[disp].value(i, q) * body * jxw;
    }
    fext_cell += fbody_cell;
    // Tractions: pressure acts against the outward normal (compression positive); a control's
    // faces carry its current pressure lambda_k.
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary()) continue;
      const auto id = cell->face(f)->boundary_id();
      bool reinit = false;
      const auto add_traction = [&](BcKind kind, int component, double value) {
        if (!reinit) ffv.reinit(cell, f), reinit = true;
        for (unsigned q = 0; q < face_quadrature_.size(); ++q) {
          Tensor<1, dim> tr;
          if (kind == BcKind::Pressure)
            tr = -value * ffv.normal_vector(q);
          else
            tr[component] = value;
          for (unsigned i = 0; i < n_dofs; ++i)
            fext_cell(i) += ffv[disp].value(i, q) * tr * weight(ffv, q, axi);
        }
      };
      for (const auto& bc : cfg_.boundary)
        if (bc.kind != BcKind::Displacement && faces_.at(bc.face).id == id)
          add_traction(bc.kind, bc.component, bc.at(t));
      for (std::size_t k = 0; k < n_c; ++k)
        for (const auto& name : cfg_.controls[k].faces)
          if (faces_.at(name).id == id) add_traction(BcKind::Pressure, 0, lambda_[k]);
    }
    for (unsigned i = 0; i < n_dofs; ++i)
      r_cell(i) = fext_cell(i) - fint_cell(i);
    cell->get_dof_indices(dofs);
    constraints.distribute_local_to_global(k_cell, r_cell, dofs, matrix_, rhs_);
    f_int_.add(dofs, fint_cell);
    f_ext.add(dofs, fext_cell);
    if (has_body) f_body_.add(dofs, fbody_cell);
    for (std::size_t k = 0; k < n_c; ++k)
      control_grad_[k].add(dofs, h_cell[k]);
  }
  matrix_.compress(VectorOperation::add);
  rhs_.compress(VectorOperation::add);
  f_int_.compress(VectorOperation::add);
  f_ext.compress(VectorOperation::add);
  f_body_.compress(VectorOperation::add);
  matrix_fresh_ = true;

  // Volume averages and the control conditions c_k = g_k(avg sigma, avg eps) - g_k(0) - target.
  Utilities::MPI::sum(ArrayView<const double>(avg.data(), avg.size()), comm_,
                      ArrayView<double>(avg.data(), avg.size()));
  for (int k = 0; k < 6; ++k)
    ev.avg_sigma[k] = avg[1 + k] / avg[0], ev.avg_deps[k] = avg[7 + k] / avg[0];
  eps_avg_trial_ = eps_avg_n_ + ev.avg_deps;
  double c2 = 0;
  for (std::size_t k = 0; k < n_c; ++k) {
    control_grad_[k].compress(VectorOperation::add);
    control_grad_[k] *= 1.0 / avg[0];
    const auto& w = control_w_[k];
    const auto& c = cfg_.controls[k];
    ev.control.push_back(w.a.dot(ev.avg_sigma) + w.b.dot(eps_avg_trial_) - g0_[k] -
                         (c.value + c.rate * t));
    const double cscale = w.on_stress ? std::max(ev.avg_sigma.norm(), 1e-300) : 1.0;
    c2 += std::pow(ev.control.back() / cscale, 2);
  }
  // Every rank must agree whether the evaluation is usable.
  ev.ok = Utilities::MPI::min(ev.ok ? 1 : 0, comm_) == 1;
  ev.cut_factor = Utilities::MPI::min(ev.cut_factor, comm_);
  if (!ev.ok && ev.reason.empty()) ev.reason = "a quadrature point on another rank";
  ev.residual = rhs_.l2_norm();
  ev.scale = std::max(f_int_.l2_norm(), f_ext.l2_norm());
  ev.merit = std::sqrt(ev.residual * ev.residual + ev.scale * ev.scale * c2);
  if (ev.ok && !std::isfinite(ev.merit)) {
    ev.ok = false;
    ev.reason = "non-finite residual";
    ev.cut_factor = cfg_.loading.cut;
  }
  ++n_assemblies_;
  assembly_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ev;
}

template <int dim> void Solver<dim>::commit() {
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
  lambda_n_ = lambda_;
  eps_avg_n_ = eps_avg_trial_;
}

template class Solver<2>;
template class Solver<3>;

} // namespace clastic::fem
