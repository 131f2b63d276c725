// Running the continuum solver: a FemConfig in, a report of every converged load step out.
// The interface is free of deal.II; the solver itself lives in src/solver_*.cpp.
#pragma once

#include "clastic/core/log.hpp"
#include "clastic/fem/config.hpp"

#include <mpi.h>

#include <string>
#include <vector>

namespace clastic {
class InputFile;
class ParamValues;
} // namespace clastic

namespace clastic::fem {

/// One converged load step (values identical on every rank).
struct StepRecord {
  double load_factor = 0; ///< the load factor (pseudo-time, glossary) at the end of the step
  double load_step = 0;   ///< the load-factor increment of the step
  int newton_iterations = 0;
  int cutbacks = 0;              ///< cut-backs before this step converged
  std::vector<double> residuals; ///< relative residual at each Newton iteration (first = 1st
                                 ///< evaluation after the predictor)
  double load = 0;               ///< resultant force on the monitor face [N] (compression positive)
  double settlement = 0; ///< mean displacement of the monitor face [m] (into the body positive)
  // Volume averages over the body (homogeneous specimens: the material-point values).
  constitutive::Vec6 stress = constitutive::Vec6::Zero(); ///< [Pa], compression positive
  constitutive::Vec6 strain = constitutive::Vec6::Zero(); ///< engineering shear
  /// The material's internal variables (FemReport::internal_names), volume averages.
  std::array<double, constitutive::kMaxInternal> internal{};
  double v = 0;
  double yielded_fraction = 0; ///< volume fraction of quadrature points on the yield surface
  double stress_spread = 0;    ///< max over components of (max - min) over all points [Pa]
  double u_l2 = 0;             ///< ||u||_L2 over the body [m^(1 + dim/2)], a global check
  std::vector<double> control_pressure; ///< the pressure of each stress-path control [Pa]
};

enum class RunStatus { Completed, Failed };

struct FemReport {
  RunStatus status = RunStatus::Completed;
  std::vector<std::string> internal_names; ///< glossary names of StepRecord::internal[0..]
  std::string message;                     ///< why it stopped (Failed), empty otherwise
  std::vector<StepRecord> steps;           ///< step 0 is the initial state
  long n_dofs = 0;
  long n_cells = 0;
  int n_ranks = 1;
  double wall_seconds = 0;
  double assembly_seconds = 0; ///< in residual/tangent assembly (constitutive calls included)
  double solve_seconds = 0;    ///< in the linear solver (with preconditioner set-up)
  long n_assemblies = 0;
  long n_linear_solves = 0;       ///< Krylov (or direct) solves
  long n_krylov_iterations = 0;   ///< summed over the solves
  long n_amg_builds = 0;          ///< AMG hierarchies built
  double amg_seconds = 0;         ///< in AMG set-up (part of solve_seconds)
  std::vector<std::string> files; ///< outputs written (rank 0's view)
};

/// Run the boundary-value problem on `comm`. Never exits; throws InputError for inconsistent
/// input (e.g. a boundary condition on a face the mesh does not have), NumericalError only for
/// a broken linear solve. A run that cannot go on returns status Failed with the last converged
/// state written (VTU and record), and the message says why.
/// `input` and `parameters` go into the record's provenance (may be null).
FemReport run_fem(const FemConfig& cfg, MPI_Comm comm, const Log& log,
                  const InputFile* input = nullptr,
                  const std::vector<const ParamValues*>& parameters = {},
                  const std::string& command_line = "");

} // namespace clastic::fem
