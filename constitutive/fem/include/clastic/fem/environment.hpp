// MPI (and p4est, Trilinos) initialisation for a program that runs the FE solver: one object
// alive for as long as the solver is used; deal.II's MPI_InitFinalize behind a deal.II-free
// interface. Single-threaded within a rank (TBB limited to one thread): parallelism is MPI.
#pragma once

#include <memory>

namespace clastic::fem {

class MpiSession {
public:
  MpiSession(int& argc, char**& argv);
  /// For a subcommand whose arguments were already parsed: initialises with the program name
  /// only (MPI needs no arguments of ours).
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  [[nodiscard]] static int rank();
  [[nodiscard]] static int size();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace clastic::fem
