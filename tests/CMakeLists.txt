# One GoogleTest program per module; ctest runs them all (README: the test command).
function(clastic_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  clastic_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

clastic_test(test_core core/test_params.cpp core/test_record.cpp core/test_progress.cpp
             core/test_input.cpp)
target_link_libraries(test_core PRIVATE clastic::core clastic::hdf5)

# MPI batches: the same test on 1, 2 and 3 ranks (3 does not divide the item counts evenly).
add_executable(test_core_mpi core/test_mpi.cpp)
target_link_libraries(test_core_mpi PRIVATE clastic::core GTest::gtest MPI::MPI_CXX)
clastic_warnings(test_core_mpi)
foreach(np 1 2 3)
  add_test(NAME core.mpi_ranks_${np}
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${np}
                   $<TARGET_FILE:test_core_mpi>)
  # Mpi.RunsOnTheLaunchedRankCount checks that the program sees np ranks.
  set_tests_properties(core.mpi_ranks_${np} PROPERTIES TIMEOUT 120 PROCESSORS ${np}
                       ENVIRONMENT CLASTIC_EXPECT_RANKS=${np})
endforeach()

foreach(module constitutive dem fem calibration fuzz study app plot tools format)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
