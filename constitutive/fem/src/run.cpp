// run_fem: choose the space dimension once and run the solver.
#include "solver.hpp"

namespace clastic::fem {

FemReport run_fem(const FemConfig& cfg, MPI_Comm comm, const Log& log, const InputFile* input,
                  const std::vector<const ParamValues*>& parameters,
                  const std::string& command_line) {
  if (cfg.mesh.dim == 2) {
    Solver<2> s(cfg, comm, log);
    return s.run(input, parameters, command_line);
  }
  Solver<3> s(cfg, comm, log);
  return s.run(input, parameters, command_line);
}

} // namespace clastic::fem
