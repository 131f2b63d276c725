// GoogleTest main for the FE tests: MPI (and deal.II's p4est/Trilinos set-up) around the tests.
#include "clastic/fem/environment.hpp"

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  clastic::fem::MpiSession mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Only rank 0 reports, so that a 2-rank run prints one result.
  if (clastic::fem::MpiSession::rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
