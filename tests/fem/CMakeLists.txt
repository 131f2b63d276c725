# FE solver tests (constitutive/fem, deal.II). Serial tests join one GoogleTest program; the
# one-rank-against-two-ranks comparison is its own program, run under mpirun -np 2.
if(TARGET clastic_fem)
  file(GLOB CLASTIC_FEM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
  clastic_test(test_fem ${CLASTIC_FEM_TESTS} main.cpp fem_test_util.cpp)
  target_link_libraries(test_fem PRIVATE clastic::fem clastic::hdf5)

  add_executable(test_fem_mpi mpi_two_ranks.cpp main.cpp fem_test_util.cpp)
  target_link_libraries(test_fem_mpi PRIVATE clastic::fem GTest::gtest)
  clastic_warnings(test_fem_mpi)
  # As root OpenMPI needs --allow-run-as-root; --oversubscribe lets 2 ranks share fewer cores.
  add_test(NAME fem.mpi_one_vs_two_ranks
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2
                   $<TARGET_FILE:test_fem_mpi>)
  set_tests_properties(fem.mpi_one_vs_two_ranks PROPERTIES TIMEOUT 300 PROCESSORS 2)
endif()

# The command itself: exit codes and messages (main turns InputError into 2, other errors
# into 1). The failing run writes its last converged state into the test's binary directory.
if(TARGET clastic_fem AND TARGET clastic)
  add_test(NAME fem.cli_bad_input_exit_code
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clastic> -DEXPECT_RC=2
                   "-DEXPECT=bad_face.yaml:6: boundary[0].face = 'z1': no such face"
                   -DARGS=fem\;${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_face.yaml
                   -P ${PROJECT_SOURCE_DIR}/tests/app/expect_failure.cmake)
  add_test(NAME fem.cli_failure_exit_code
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clastic> -DEXPECT_RC=1
                   "-DEXPECT=(last converged state written)"
                   -DARGS=fem\;-q\;${CMAKE_CURRENT_SOURCE_DIR}/cli/softening.yaml
                   -P ${PROJECT_SOURCE_DIR}/tests/app/expect_failure.cmake
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME fem.cli_unwritable_output
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:clastic> -DEXPECT_RC=1
                   "-DEXPECT=/dev/null/fem_out: cannot create the fem output folder (output.directory): "
                   -DARGS=fem\;-q\;${CMAKE_CURRENT_SOURCE_DIR}/cli/unwritable_output.yaml
                   -P ${PROJECT_SOURCE_DIR}/tests/app/expect_failure.cmake)
endif()
