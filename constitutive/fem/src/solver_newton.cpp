// Load stepping and the global Newton iteration.
//
// A load step t -> t + dt of the load factor t (glossary load_factor, the dimensionless
// pseudo-time; dt the load step, loading.load_step):
//   1. predictor: solve K_n du = f_ext(t + dt) - f_int(sigma_n) with du = g(t + dt) - g(t) on
//      the prescribed degrees of freedom, K_n the consistent tangent of the last converged step;
//   2. corrections: K(u_k) du = R(u_k) with du = 0 on prescribed degrees of freedom, each
//      followed by a residual-decrease line search (step-42): u_k+1 = u_k + alpha du with
//      alpha = 1, 1/2, 1/4, ... until ||R(u_k+1)|| < (1 - 1e-4 alpha) ||R(u_k)||;
//   3. converged when ||R|| <= tolerance max(||f_int||, ||f_ext||) (f_int includes reactions).
// Stress-path controls add one unknown pressure lambda_k and one condition c_k = 0 each
// (config.hpp); the Newton update solves the bordered system
//   [ K    -F ] [du]   [ R ]        R = f_ext(lambda) - f_int(u),  F_k = d f_ext / d lambda_k,
//   [ h^T   0 ] [dl] = [-c ]        h_k = d c_k / du,
// by block elimination: K x = R and K W_k = F_k (one matrix, 1 + n solves), then
// (h^T W) dl = -(c + h^T x) and du = x + W dl. The line search and the convergence test use
// the merit sqrt(||R||^2 + sum (scale c_k / cscale_k)^2), cscale ||sigma|| or 1 for strains.
// The step is rejected (and cut) when a quadrature point returns Cut or Failed, the residual is
// not finite, the linear solver fails, or Newton needs more than max_iterations. A rejected
// step leaves the committed states untouched; after an easy step the load step grows.
#include "solver.hpp"

#include "clastic/core/error.hpp"

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/vector.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace clastic::fem {

using namespace dealii;

template <int dim> bool Solver<dim>::solve_linear(Vector& x, const Vector& b) {
  const auto start = std::chrono::steady_clock::now();
  x = 0;
  const double bnorm = b.l2_norm();
  bool ok = true;
  if (bnorm > 0) {
    try {
      if (cfg_.solver.linear == LinearSolver::Direct) {
        SolverControl control(1, 0);
        TrilinosWrappers::SolverDirect::AdditionalData data(false, "Amesos_Klu");
        TrilinosWrappers::SolverDirect direct(control, data);
        direct.solve(matrix_, x, b);
      } else {
        // Smoothed-aggregation AMG for elasticity: the rigid translations as near-null space.
        const auto build = [&] {
          const auto t0 = std::chrono::steady_clock::now();
          TrilinosWrappers::PreconditionAMG::AdditionalData data;
          std::vector<std::vector<bool>> modes;
          DoFTools::extract_constant_modes(dof_handler_, ComponentMask(dim, true), modes);
          data.constant_modes = modes;
          data.elliptic = true;
          data.higher_order_elements = cfg_.mesh.degree > 1;
          data.smoother_sweeps = 2;
          data.aggregation_threshold = 0.02;
          amg_ = std::make_unique<TrilinosWrappers::PreconditionAMG>();
          amg_->initialize(matrix_, data);
          matrix_fresh_ = false;
          step_start_ = false;
          amg_ref_iterations_ = 0;
          ++n_amg_builds_;
          amg_seconds_ +=
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        };
        // A hierarchy built from an older tangent is still a fixed linear preconditioner of
        // the current matrix (ML's finest level applies the matrix it points to, whose values
        // are re-assembled in place), so GMRES meets the same tolerance; reuse only trades
        // set-up time against Krylov iterations.
        const auto policy = cfg_.solver.amg_rebuild;
        bool fresh = false;
        if (!amg_ || (policy == AmgRebuild::Iteration && matrix_fresh_) ||
            (policy == AmgRebuild::Step && step_start_)) {
          build();
          fresh = true;
        }
        // Right preconditioning: the tolerance applies to the true residual ||b - A x||.
        const auto gmres_solve = [&]() -> unsigned {
          SolverControl control(static_cast<unsigned>(cfg_.solver.linear_max_iterations),
                                cfg_.solver.linear_tolerance * bnorm);
          SolverGMRES<Vector> gmres(control,
                                    typename SolverGMRES<Vector>::AdditionalData(200, true));
          x = 0;
          try {
            gmres.solve(matrix_, x, b, *amg_);
          } catch (const SolverControl::NoConvergence&) {
            n_krylov_ += control.last_step();
            throw;
          }
          n_krylov_ += control.last_step();
          return control.last_step();
        };
        unsigned its = 0;
        try {
          its = gmres_solve();
        } catch (const SolverControl::NoConvergence&) {
          if (fresh) throw;
          build(); // a stale hierarchy may be too weak: one retry with the current tangent
          fresh = true;
          its = gmres_solve();
        }
        if (fresh || amg_ref_iterations_ == 0)
          amg_ref_iterations_ = std::max(its, 1u);
        else if (policy == AmgRebuild::Adaptive &&
                 its > cfg_.solver.amg_growth * amg_ref_iterations_)
          amg_.reset(); // the next solve builds a hierarchy of its matrix
      }
    } catch (const SolverControl::NoConvergence&) {
      ok = false;
    }
  }
  ++n_linear_solves_;
  solve_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ok;
}

template <int dim>
bool Solver<dim>::solve_update(const Evaluation& ev, const AffineConstraints<double>& cons,
                               const AffineConstraints<double>& hom, Vector& du,
                               std::vector<double>& dlambda) {
  if (!solve_linear(du, rhs_)) return false;
  cons.distribute(du);
  const auto n = static_cast<unsigned>(control_load_.size());
  dlambda.assign(n, 0.0);
  if (n == 0) return true;
  std::vector<Vector> W(n, Vector(owned_, comm_));
  for (unsigned l = 0; l < n; ++l) {
    if (!solve_linear(W[l], control_load_[l])) return false;
    hom.distribute(W[l]);
  }
  FullMatrix<double> S(n, n);
  dealii::Vector<double> r(n), d(n);
  for (unsigned k = 0; k < n; ++k) {
    r(k) = ev.control[k] + control_grad_[k] * du;
    for (unsigned l = 0; l < n; ++l)
      S(k, l) = control_grad_[k] * W[l];
  }
  // S is regular when each control's pressure changes its own condition (e.g. a lateral
  // pressure and p): a singular S means the controls cannot be met by these faces.
  try {
    S.gauss_jordan();
  } catch (...) {
    return false;
  }
  S.vmult(d, r);
  for (unsigned l = 0; l < n; ++l) {
    dlambda[l] = -d(l);
    if (!std::isfinite(dlambda[l])) return false;
    du.add(dlambda[l], W[l]);
  }
  return true;
}

template <int dim>
bool Solver<dim>::newton_step(double t, double dt, StepRecord& rec, double& cut_factor,
                              std::string& why) {
  AffineConstraints<double> inhom, hom;
  make_constraints(t, t + dt, inhom, hom);
  const double t1 = t + dt;
  Vector ghosted(owned_, relevant_, comm_);
  Vector du(owned_, comm_), work(owned_, comm_);
  std::vector<double> dlambda;
  cut_factor = cfg_.loading.cut;
  lambda_ = lambda_n_;
  step_start_ = true;

  // Evaluate the law at iterate `u` (increment from the committed u_n).
  const auto evaluate_at = [&](const Vector& u) {
    work = u;
    work -= u_n_;
    ghosted = work;
    return evaluate(ghosted, false, t1, hom);
  };

  // 1. predictor
  ghosted = 0;
  const Evaluation ev_pred = evaluate(ghosted, true, t1, inhom);
  if (!solve_update(ev_pred, inhom, hom, du, dlambda)) {
    why = control_load_.empty() ? "linear solver did not converge (predictor)"
                                : "linear solve failed (predictor): the Krylov solver did not "
                                  "converge or the controls' matrix h^T W is singular";
    return false;
  }
  u_ = u_n_;
  u_ += du;
  for (std::size_t k = 0; k < lambda_.size(); ++k)
    lambda_[k] += dlambda[k];
  int solves = 1;
  Evaluation ev = evaluate_at(u_);
  rec.residuals.clear();

  // 2. corrections
  while (true) {
    if (!ev.ok) {
      cut_factor = std::min(cut_factor, ev.cut_factor);
      why = fmt::format("material point: {}", ev.reason);
      return false;
    }
    const double scale = std::max(ev.scale, 1e-300);
    rec.residuals.push_back(ev.merit / scale);
    if (ev.merit <= std::max(cfg_.solver.tolerance * scale, cfg_.solver.abs_tolerance)) {
      rec.newton_iterations = solves;
      return true;
    }
    if (solves >= cfg_.solver.max_iterations) {
      why = fmt::format("Newton did not converge in {} iterations (relative residual {:.3e})",
                        solves, ev.merit / scale);
      return false;
    }
    if (!solve_update(ev, hom, hom, du, dlambda)) {
      why = fmt::format(
          "linear solve failed (Newton iteration {}){}", solves,
          control_load_.empty() ? "" : " (Krylov, or the controls' matrix h^T W singular)");
      return false;
    }
    ++solves;
    const std::vector<double> lambda_k = lambda_;

    const int n_tries = cfg_.solver.line_search ? cfg_.solver.max_line_search : 1;
    double alpha = 1;
    Vector u_try(owned_, comm_);
    Evaluation ev_try;
    for (int k = 0; k < n_tries; ++k, alpha *= 0.5) {
      u_try = u_;
      u_try.add(alpha, du);
      for (std::size_t c = 0; c < lambda_.size(); ++c)
        lambda_[c] = lambda_k[c] + alpha * dlambda[c];
      ev_try = evaluate_at(u_try);
      if (ev_try.ok && (!cfg_.solver.line_search || ev_try.merit < (1 - 1e-4 * alpha) * ev.merit))
        break;
    }
    // Without sufficient decrease the shortest step is kept if usable (max_iterations bounds
    // the loop); an unusable one ends the step at the top of the loop.
    u_ = u_try;
    ev = ev_try;
  }
}

template <int dim>
FemReport Solver<dim>::run(const InputFile* input,
                           const std::vector<const ParamValues*>& parameters,
                           const std::string& command_line) {
  const auto start = std::chrono::steady_clock::now();
  FemReport rep;
  for (const auto& iv : law_.internals())
    rep.internal_names.push_back(iv.name);
  setup();
  rep.n_dofs = static_cast<long>(dof_handler_.n_dofs());
  rep.n_cells = static_cast<long>(tria_.n_global_active_cells());
  rep.n_ranks = static_cast<int>(Utilities::MPI::n_mpi_processes(comm_));
  if (rank0_)
    log_.info(fmt::format("fem: {}-D, Q{}, {} cells, {} unknowns, {} rank(s)", dim,
                          cfg_.mesh.degree, rep.n_cells, rep.n_dofs, rep.n_ranks));

  // The initial state must balance the loads at t = 0 (e.g. p0 on the traction faces). Its
  // stresses are given, so they are assembled as they are (no zero-increment law call).
  {
    AffineConstraints<double> inhom, hom;
    make_constraints(0, 0, inhom, hom);
    Vector zero(owned_, relevant_, comm_);
    const auto ev = evaluate(zero, true, 0.0, hom);
    // The held quantities of the controls start from the initial state (strain zero).
    for (std::size_t k = 0; k < g0_.size(); ++k)
      g0_[k] = control_w_[k].a.dot(ev.avg_sigma);
    const double r0 = ev.residual / std::max(ev.scale, 1e-300);
    if (r0 > 1e-6 && rank0_)
      log_.warn(fmt::format("fem: the initial stress is not in equilibrium with the loads at "
                            "load factor 0 (relative residual {:.2e}); the first step absorbs it",
                            r0));
  }
  rep.steps.push_back(measure(0));

  const auto& L = cfg_.loading;
  double t = 0, dt = L.load_step; // load factor and load step
  int cutbacks = 0, n_steps = 0;
  long attempts = 0;
  while (t < L.load_factor_end * (1 - 1e-12)) {
    if (++attempts > L.max_steps) {
      rep.status = RunStatus::Failed;
      rep.message = fmt::format("stopped at load factor {:.6g} of {:.6g}: max_steps = {} "
                                "load-step attempts reached (raise loading.max_steps or "
                                "load_step_max)",
                                t, L.load_factor_end, L.max_steps);
      break;
    }
    const double h = std::min(dt, L.load_factor_end - t);
    StepRecord rec;
    double cut = 1;
    std::string why;
    if (newton_step(t, h, rec, cut, why)) {
      commit();
      t += h;
      ++n_steps;
      StepRecord m = measure(t);
      m.load_step = h;
      m.newton_iterations = rec.newton_iterations;
      m.residuals = rec.residuals;
      m.cutbacks = cutbacks;
      rep.steps.push_back(m);
      if (rank0_) {
        std::string rs;
        for (double r : rec.residuals)
          rs += fmt::format(" {:.1e}", r);
        log_.detail(fmt::format("step {:4d} load factor {:.5g} load step {:.3g} newton {:2d} "
                                "residuals{}",
                                n_steps, t, h, rec.newton_iterations, rs));
      }
      if (cfg_.output.vtu && cfg_.output.vtu_every > 0 && n_steps % cfg_.output.vtu_every == 0)
        write_vtu(n_steps, t);
      if (rec.newton_iterations <= L.easy_iterations)
        dt = std::min(h * L.growth, L.load_step_max);
      else
        dt = h;
      cutbacks = 0;
    } else {
      u_ = u_n_; // roll back: trial states are recomputed from the committed ones
      lambda_ = lambda_n_;
      ++cutbacks;
      dt = h * std::min(L.cut, cut);
      if (rank0_)
        log_.detail(
            fmt::format("step at load factor {:.5g} load step {:.3g} rejected ({}); load step "
                        "-> {:.3g}",
                        t, h, why, dt));
      if (dt < L.load_step_min) {
        rep.status = RunStatus::Failed;
        rep.message = fmt::format("cannot go on at load factor {:.6g} of {:.6g}: the load step "
                                  "was cut below load_step_min = {:.3g} after {} cut-backs; last "
                                  "reason: {}",
                                  t, L.load_factor_end, L.load_step_min, cutbacks, why);
        break;
      }
    }
  }

  // The last converged state is always written (also, and especially, on failure).
  if (cfg_.output.vtu) write_vtu(n_steps, t);
  rep.assembly_seconds = Utilities::MPI::max(assembly_seconds_, comm_);
  rep.solve_seconds = Utilities::MPI::max(solve_seconds_, comm_);
  rep.n_assemblies = n_assemblies_;
  rep.n_linear_solves = n_linear_solves_;
  rep.n_krylov_iterations = n_krylov_;
  rep.n_amg_builds = n_amg_builds_;
  rep.amg_seconds = Utilities::MPI::max(amg_seconds_, comm_);
  rep.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (cfg_.output.write_record) write_record(rep, input, parameters, command_line);
  if (rank0_) {
    if (cfg_.output.vtu)
      rep.files.push_back(cfg_.output.directory + "/" + cfg_.output.stem + ".pvd");
    if (cfg_.output.write_record)
      rep.files.push_back(cfg_.output.directory + "/" + cfg_.output.stem + ".h5");
  }
  return rep;
}

template bool Solver<2>::solve_update(const Evaluation&, const AffineConstraints<double>&,
                                      const AffineConstraints<double>&, Vector&,
                                      std::vector<double>&);
template bool Solver<3>::solve_update(const Evaluation&, const AffineConstraints<double>&,
                                      const AffineConstraints<double>&, Vector&,
                                      std::vector<double>&);
template bool Solver<2>::solve_linear(Vector&, const Vector&);
template bool Solver<3>::solve_linear(Vector&, const Vector&);
template bool Solver<2>::newton_step(double, double, StepRecord&, double&, std::string&);
template bool Solver<3>::newton_step(double, double, StepRecord&, double&, std::string&);
template FemReport Solver<2>::run(const InputFile*, const std::vector<const ParamValues*>&,
                                  const std::string&);
template FemReport Solver<3>::run(const InputFile*, const std::vector<const ParamValues*>&,
                                  const std::string&);

} // namespace clastic::fem
