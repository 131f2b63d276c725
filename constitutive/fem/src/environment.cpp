#include "clastic/fem/environment.hpp"

#include <deal.II/base/mpi.h>

namespace clastic::fem {

struct MpiSession::Impl {
  dealii::Utilities::MPI::MPI_InitFinalize mpi;
  Impl(int& argc, char**& argv) : mpi(argc, argv, 1) {}
};

MpiSession::MpiSession(int& argc, char**& argv) : impl_(std::make_unique<Impl>(argc, argv)) {}
MpiSession::MpiSession() {
  // MPI may keep argv: storage with program lifetime.
  static int argc = 1;
  static char name[] = "clastic";
  static char* args[] = {name, nullptr};
  static char** argv = args;
  impl_ = std::make_unique<Impl>(argc, argv);
}
MpiSession::~MpiSession() = default;
int MpiSession::rank() {
  return static_cast<int>(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD));
}
int MpiSession::size() {
  return static_cast<int>(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD));
}

} // namespace clastic::fem
