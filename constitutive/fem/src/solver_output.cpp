// What a converged step leaves behind: the curve (load, settlement), volume averages of the
// state, VTU/PVTU fields for ParaView and the HDF5 record (rank 0).
#include "solver.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"

#include <deal.II/base/data_out_base.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/data_out.h>

#include <fmt/format.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <limits>

namespace clastic::fem {

using namespace dealii;
using constitutive::Vec6;

namespace {

/// "hold p on y1 z1; hold path (slope 1.5) on x1": what each column of control_pressure is.
std::string control_columns(const std::vector<ControlConfig>& controls) {
  std::string out;
  for (const auto& c : controls) {
    if (!out.empty()) out += "; ";
    switch (c.hold) {
    case ControlHold::P:
      out += "hold p";
      break;
    case ControlHold::Q:
      out += fmt::format("hold q (axial {})", "xyz"[c.axial]);
      break;
    case ControlHold::EpsV:
      out += "hold eps_v";
      break;
    case ControlHold::Path:
      out += fmt::format("hold path (slope {})", c.slope);
      break;
    }
    out += " on";
    for (const auto& f : c.faces)
      out += " " + f;
  }
  return out;
}

} // namespace

template <int dim> StepRecord Solver<dim>::measure(double t) const {
  StepRecord r;
  r.load_factor = t;
  Vector u(owned_, relevant_, comm_);
  u = u_n_;

  // Volume averages over the body; total strain from the displacement (compression positive).
  const bool axi = cfg_.mesh.axisymmetric;
  FEValues<dim> fv(mapping_, fe_, quadrature_,
                   update_values | update_gradients | update_JxW_values | update_quadrature_points);
  const FEValuesExtractors::Vector disp(0);
  std::vector<SymmetricTensor<2, dim>> eps(quadrature_.size());
  std::vector<Tensor<1, dim>> u_q(quadrature_.size());
  // [volume, stress(6), strain(6), v, yielded volume, |u|^2, internal variables (pc, ...)]
  constexpr int kIv = 16;
  std::array<double, kIv + constitutive::kMaxInternal> sums{};
  const std::size_t n_iv = law_.internals().size();
  std::array<double, 6> s_max, s_min;
  s_max.fill(-std::numeric_limits<double>::infinity());
  s_min.fill(std::numeric_limits<double>::infinity());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    fv[disp].get_function_symmetric_gradients(u, eps);
    if (axi) fv[disp].get_function_values(u, u_q);
    const auto data = history_.get_data(CellIt(cell));
    for (unsigned q = 0; q < quadrature_.size(); ++q) {
      const double w = weight(fv, q, axi);
      const auto& s = data[q]->committed;
      const Vec6 e = -voigt<dim>(eps[q], axi ? u_q[q][0] / fv.quadrature_point(q)[0] : 0.0);
      sums[0] += w;
      for (int k = 0; k < 6; ++k)
        sums[1 + k] += w * s.stress[k], sums[7 + k] += w * e[k];
      for (std::size_t k = 0; k < n_iv; ++k)
        sums[kIv + k] += w * s.internal[k];
      sums[13] += w * s.v;
      sums[14] += data[q]->plastic_committed ? w : 0.0;
      for (int k = 0; k < 6; ++k)
        s_max[k] = std::max(s_max[k], s.stress[k]), s_min[k] = std::min(s_min[k], s.stress[k]);
    }
  }
  // ||u||_L2 with two more Gauss points: exact for the patch-test field on distorted cells
  // (|u|^2 times the Jacobian of a trilinear map is of degree 2 k + 2 per direction).
  const QGauss<dim> fine(static_cast<unsigned>(cfg_.mesh.degree) + 2);
  FEValues<dim> fvu(mapping_, fe_, fine,
                    update_values | update_JxW_values | update_quadrature_points);
  std::vector<Tensor<1, dim>> uf_q(fine.size());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fvu.reinit(cell);
    fvu[disp].get_function_values(u, uf_q);
    for (unsigned q = 0; q < fine.size(); ++q)
      sums[15] += weight(fvu, q, axi) * uf_q[q].norm_square();
  }
  Utilities::MPI::sum(ArrayView<const double>(sums.data(), sums.size()), comm_,
                      ArrayView<double>(sums.data(), sums.size()));
  const double V = sums[0];
  for (int k = 0; k < 6; ++k)
    r.stress[k] = sums[1 + k] / V, r.strain[k] = sums[7 + k] / V;
  for (std::size_t k = 0; k < n_iv; ++k)
    r.internal[k] = sums[kIv + k] / V;
  r.v = sums[13] / V;
  r.yielded_fraction = sums[14] / V;
  r.u_l2 = std::sqrt(sums[15]);
  r.control_pressure = lambda_n_;
  for (int k = 0; k < 6; ++k)
    r.stress_spread = std::max(r.stress_spread, Utilities::MPI::max(s_max[k], comm_) -
                                                    Utilities::MPI::min(s_min[k], comm_));

  // Curve: resultant force on the monitor face (the reaction of a displaced face, or the
  // applied load of a traction face) and the face's mean displacement, both along d; positive
  // when they point into the body (-d): d is the face's outward normal or the chosen axis.
  // At equilibrium f_int = f_body + f_face on the face's nodes, so the face force is
  // f_int - f_body: the share of the weight lumped on the face's nodes (a layer of cells
  // gamma h / 6 per unit area with Q2) belongs to the body, not to the face, and would bias
  // the load by O(h).
  if (!cfg_.output.monitor_face.empty()) {
    const auto& info = faces_.at(cfg_.output.monitor_face);
    int axis = cfg_.output.monitor_component;
    double sign = 1;
    if (axis < 0) {
      if (info.normal_axis < 0)
        throw InputError({"<input>", 0, 0}, "output.monitor_face", cfg_.output.monitor_face,
                         "a curved face has no single normal",
                         "a planar face, or monitor_component: x, y or z");
      axis = info.normal_axis;
      sign = info.normal_sign;
    }
    ComponentMask mask(dim, false);
    mask.set(static_cast<unsigned>(axis), true);
    const IndexSet on_face = DoFTools::extract_boundary_dofs(dof_handler_, mask, {info.id});
    double force = 0;
    for (const auto i : on_face)
      if (owned_.is_element(i)) force += f_int_[i] - f_body_[i];
    FEFaceValues<dim> ffv(mapping_, fe_, face_quadrature_,
                          update_values | update_JxW_values | update_quadrature_points);
    std::vector<Tensor<1, dim>> uf(face_quadrature_.size());
    double area = 0, u_int = 0;
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      for (const auto f : cell->face_indices()) {
        if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != info.id) continue;
        ffv.reinit(cell, f);
        ffv[disp].get_function_values(u, uf);
        for (unsigned q = 0; q < face_quadrature_.size(); ++q)
          area += weight(ffv, q, axi), u_int += uf[q][axis] * weight(ffv, q, axi);
      }
    }
    std::array<double, 3> s{force, area, u_int};
    Utilities::MPI::sum(ArrayView<const double>(s.data(), 3), comm_,
                        ArrayView<double>(s.data(), 3));
    r.load = -sign * s[0];
    r.settlement = -sign * s[2] / s[1];
  }
  return r;
}

template <int dim> void Solver<dim>::write_vtu(int step, double t) {
  namespace fs = std::filesystem;
  if (rank0_) fs::create_directories(cfg_.output.directory);
  MPI_Barrier(comm_);
  Vector u(owned_, relevant_, comm_);
  u = u_n_;

  // Cell data: averages over the cell's quadrature points.
  const auto n = tria_.n_active_cells();
  dealii::Vector<float> p(n), q(n), eps_p(n), eps_v_p(n), yielded(n), iters(n), rank(n);
  const auto& ivs = law_.internals(); // pc, breakage, ...: one cell field each, by name
  std::vector<dealii::Vector<float>> iv(ivs.size(), dealii::Vector<float>(n));
  for (const auto& cell : tria_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    const auto data = history_.get_data(cell);
    const auto k = cell->active_cell_index();
    const double w = 1.0 / static_cast<double>(data.size());
    double sp = 0, sq = 0, se = 0, sv = 0, sy = 0;
    std::array<double, constitutive::kMaxInternal> siv{};
    int it = 0;
    for (const auto& d : data) {
      sp += w * constitutive::mean_stress(d->committed.stress);
      sq += w * constitutive::deviator_q(d->committed.stress);
      for (std::size_t j = 0; j < ivs.size(); ++j)
        siv[j] += w * d->committed.internal[j];
      se += w * constitutive::shear_strain(d->committed.eps_p);
      sv += w * constitutive::volumetric_strain(d->committed.eps_p);
      sy += w * (d->plastic_committed ? 1.0 : 0.0);
      it = std::max(it, d->iterations_committed);
    }
    p[k] = static_cast<float>(sp), q[k] = static_cast<float>(sq);
    for (std::size_t j = 0; j < ivs.size(); ++j)
      iv[j][k] = static_cast<float>(siv[j]);
    eps_p[k] = static_cast<float>(se), eps_v_p[k] = static_cast<float>(sv);
    yielded[k] = static_cast<float>(sy), iters[k] = static_cast<float>(it);
    rank[k] = static_cast<float>(tria_.locally_owned_subdomain());
  }

  DataOut<dim> out;
  out.attach_dof_handler(dof_handler_);
  const std::vector<std::string> names(dim, "displacement");
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> interp(
      dim, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(u, names, DataOut<dim>::type_dof_data, interp);
  out.add_data_vector(p, "p");
  out.add_data_vector(q, "q");
  for (std::size_t j = 0; j < ivs.size(); ++j)
    out.add_data_vector(iv[j], ivs[j].name);
  out.add_data_vector(eps_p, "eps_q_p");
  out.add_data_vector(eps_v_p, "eps_v_p");
  out.add_data_vector(yielded, "yielding");
  out.add_data_vector(iters, "iterations");
  out.add_data_vector(rank, "rank");
  out.build_patches(mapping_, static_cast<unsigned>(cfg_.mesh.degree),
                    DataOut<dim>::curved_inner_cells);
  const auto pvtu = out.write_vtu_with_pvtu_record(cfg_.output.directory + "/", cfg_.output.stem,
                                                   static_cast<unsigned>(step), comm_, 5, 0);
  if (rank0_) {
    pvd_.emplace_back(t, pvtu);
    std::ofstream pvd(cfg_.output.directory + "/" + cfg_.output.stem + ".pvd");
    DataOutBase::write_pvd_record(pvd, pvd_);
  }
}

template <int dim>
void Solver<dim>::write_record(const FemReport& rep, const InputFile* input,
                               const std::vector<const ParamValues*>& parameters,
                               const std::string& command_line) {
  // Gather the per-cell final state on rank 0 (every rank takes part): centre, yielded fraction,
  // p, q, plastic shear strain and the material's internal variables.
  const auto& ivs = law_.internals();
  const std::size_t row_size = dim + 4 + ivs.size();
  std::vector<double> mine;
  for (const auto& cell : tria_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    const auto data = history_.get_data(cell);
    const auto c = cell->center();
    for (int d = 0; d < dim; ++d)
      mine.push_back(c[d]);
    double y = 0, p = 0, q = 0, e = 0;
    std::array<double, constitutive::kMaxInternal> iv{};
    const double w = 1.0 / static_cast<double>(data.size());
    for (const auto& pd : data) {
      y += w * (pd->plastic_committed ? 1.0 : 0.0);
      p += w * constitutive::mean_stress(pd->committed.stress);
      q += w * constitutive::deviator_q(pd->committed.stress);
      e += w * constitutive::shear_strain(pd->committed.eps_p);
      for (std::size_t k = 0; k < ivs.size(); ++k)
        iv[k] += w * pd->committed.internal[k];
    }
    mine.insert(mine.end(), {y, p, q, e});
    mine.insert(mine.end(), iv.begin(), iv.begin() + static_cast<std::ptrdiff_t>(ivs.size()));
  }
  const auto all = Utilities::MPI::gather(comm_, mine, 0);
  if (!rank0_) return;
  std::vector<double> final_cells;
  for (const auto& part : all)
    final_cells.insert(final_cells.end(), part.begin(), part.end());
  namespace fs = std::filesystem;
  fs::create_directories(cfg_.output.directory);
  RecordWriter w(cfg_.output.directory + "/" + cfg_.output.stem + ".h5", "fem");
  w.provenance(input, command_line);
  for (const auto* v : parameters)
    w.parameters(*v);
  const auto n = rep.steps.size();
  std::vector<double> load_factor(n), load(n), settlement(n), p(n), q(n), ev(n), eq(n), v(n), yf(n),
      res(n), sigma(6 * n), eps(6 * n);
  std::vector<std::vector<double>> iv(ivs.size(), std::vector<double>(n));
  std::vector<std::int64_t> iters(n), cuts(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = rep.steps[i];
    load_factor[i] = s.load_factor, load[i] = s.load, settlement[i] = s.settlement;
    p[i] = constitutive::mean_stress(s.stress), q[i] = constitutive::deviator_q(s.stress);
    ev[i] = constitutive::volumetric_strain(s.strain), eq[i] = constitutive::shear_strain(s.strain);
    for (std::size_t k = 0; k < ivs.size(); ++k)
      iv[k][i] = s.internal[k];
    v[i] = s.v, yf[i] = s.yielded_fraction;
    res[i] = s.residuals.empty() ? 0.0 : s.residuals.back();
    iters[i] = s.newton_iterations, cuts[i] = s.cutbacks;
    for (int k = 0; k < 6; ++k)
      sigma[6 * i + k] = s.stress[k], eps[6 * i + k] = s.strain[k];
  }
  w.write("series/load_factor", load_factor); // pseudo-time, not a time in s
  w.write("series/load", load);
  w.write("series/settlement", settlement);
  w.write("series/p", p);
  w.write("series/q", q);
  w.write("series/eps_v", ev);
  w.write("series/eps_q", eq);
  for (std::size_t k = 0; k < ivs.size(); ++k)
    w.write("series/" + ivs[k].name, iv[k]);
  w.write("series/v", v);
  w.write("series/yielded_fraction", yf);
  w.write("series/residual", res);
  w.write("series/iterations", iters);
  w.write("series/cutbacks", cuts);
  w.write("series/sigma", sigma, n, 6);
  w.write("series/eps", eps, n, 6);
  // The pressure of each stress-path control, the unknown the bordered Newton solves for beside
  // the displacements (one column per control, in input order); on the smooth specimen it is
  // the lateral stress of the driver. Written only when the run has controls.
  if (const std::size_t nk = cfg_.controls.size(); nk > 0) {
    std::vector<double> cp(n * nk);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < nk; ++k)
        cp[nk * i + k] = rep.steps[i].control_pressure.at(k);
    w.write("series/control_pressure", cp, n, nk);
    w.attribute("series/control_pressure", "columns", control_columns(cfg_.controls));
  }
  // The last converged state per cell (centre, yielded fraction, p, q, plastic shear strain),
  // for plots of the yielded zone without a VTU reader.
  const auto& f = final_cells;
  const std::size_t nc = f.size() / row_size;
  std::vector<double> pos(nc * dim), yl(nc), fp(nc), fq(nc), fe(nc);
  std::vector<std::vector<double>> fiv(ivs.size(), std::vector<double>(nc));
  for (std::size_t c = 0; c < nc; ++c) {
    const double* row = &f[c * row_size];
    for (int d = 0; d < dim; ++d)
      pos[c * dim + d] = row[d];
    yl[c] = row[dim], fp[c] = row[dim + 1], fq[c] = row[dim + 2], fe[c] = row[dim + 3];
    for (std::size_t k = 0; k < ivs.size(); ++k)
      fiv[k][c] = row[dim + 4 + k];
  }
  w.write("final/position", pos, nc, dim);
  w.write("final/yielding", yl);
  w.write("final/p", fp);
  w.write("final/q", fq);
  w.write("final/eps_q_p", fe);
  for (std::size_t k = 0; k < ivs.size(); ++k)
    w.write("final/" + ivs[k].name, fiv[k]);
  w.attribute("/", "status", rep.status == RunStatus::Completed ? "completed" : "failed");
  w.attribute("/", "message", rep.message);
  w.attribute("/", "dofs", static_cast<std::int64_t>(rep.n_dofs));
  w.attribute("/", "cells", static_cast<std::int64_t>(rep.n_cells));
  w.attribute("/", "ranks", static_cast<std::int64_t>(rep.n_ranks));
  w.attribute("/", "monitor_face", cfg_.output.monitor_face);
  w.commit();
}

template StepRecord Solver<2>::measure(double) const;
template StepRecord Solver<3>::measure(double) const;
template void Solver<2>::write_vtu(int, double);
template void Solver<3>::write_vtu(int, double);
template void Solver<2>::write_record(const FemReport&, const InputFile*,
                                      const std::vector<const ParamValues*>&, const std::string&);
template void Solver<3>::write_record(const FemReport&, const InputFile*,
                                      const std::vector<const ParamValues*>&, const std::string&);

} // namespace clastic::fem
