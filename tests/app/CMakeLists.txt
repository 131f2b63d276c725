# Whole-program checks of the `clastic` executable: version, help, exit codes, generated docs.
set(CLASTIC_EXE $<TARGET_FILE:clastic>)

add_test(NAME app.version COMMAND ${CLASTIC_EXE} --version)
set_tests_properties(app.version PROPERTIES PASS_REGULAR_EXPRESSION "clastic [0-9]+\\.[0-9]+\\.[0-9]+")

add_test(NAME app.help COMMAND ${CLASTIC_EXE} --help)
set_tests_properties(app.help PROPERTIES PASS_REGULAR_EXPRESSION "params.*element-test.*crush.*dem.*bench")

add_test(NAME app.no_subcommand_fails COMMAND ${CLASTIC_EXE})
set_tests_properties(app.no_subcommand_fails PROPERTIES WILL_FAIL TRUE)

add_test(NAME app.params_unknown_section
         COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DEXPECT_RC=2
                 "-DEXPECT=section = 'nonsense': no such section; allowed: one of: material"
                 -DARGS=params\;nonsense -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)

# docs/parameters.md and the glossary in docs/records.md are generated from the declarations;
# this fails when they are stale (regenerate with: cmake --build build --target update-docs).
# The docs describe the full build (with the deal.II solver, whose fem.* tables are listed), so
# the check runs only there.
if(TARGET clastic_fem)
  add_test(NAME app.docs_parameters_current
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DSRC=${PROJECT_SOURCE_DIR}
                   -DMODE=check -P ${PROJECT_SOURCE_DIR}/cmake/ClasticDocs.cmake)
endif()

# cmake --install gives a prefix with the executable, libraries, headers and a working
# find_package(Clastic) config.
add_test(NAME app.install_and_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(app.install_and_find_package PROPERTIES TIMEOUT 600)

# `clastic crush` under mpirun -np 1 and -np 2 gives bitwise the same record (grains run
# round-robin on the ranks; each depends only on its seed).
if(TARGET clastic_dem AND MPIEXEC_EXECUTABLE)
  add_executable(crush_compare_records crush_compare_records.cpp)
  target_link_libraries(crush_compare_records PRIVATE clastic::core)
  clastic_warnings(crush_compare_records)
  add_test(NAME app.crush_mpi_one_vs_two_ranks
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DCOMPARE=$<TARGET_FILE:crush_compare_records>
                   -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DNPFLAG=${MPIEXEC_NUMPROC_FLAG}
                   -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/crush_mpi.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/crush_mpi
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/crush_mpi.cmake)
  set_tests_properties(app.crush_mpi_one_vs_two_ranks PROPERTIES TIMEOUT 300 PROCESSORS 2)
endif()

# `clastic dem run` resumed from a checkpoint (on another thread count) ends bitwise where the
# uninterrupted run ends: every dataset of /series, /breaks and /final.
if(TARGET clastic_dem)
  add_executable(dem_compare_records dem_compare_records.cpp)
  target_link_libraries(dem_compare_records PRIVATE clastic::core)
  clastic_warnings(dem_compare_records)
  add_test(NAME app.dem_resume_bitwise
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DCOMPARE=$<TARGET_FILE:dem_compare_records>
                   -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/dem_resume.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/dem_resume
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/dem_resume.cmake)
  set_tests_properties(app.dem_resume_bitwise PROPERTIES TIMEOUT 300 PROCESSORS 2)
endif()

# `clastic lab` ended at a step (in a stage; in a fan after one probe finished) and resumed from
# its checkpoints writes bitwise the record of the uninterrupted run; a changed input, a
# truncated and a foreign checkpoint are refused with their messages (lab_resume.cmake).
if(TARGET clastic_dem)
  add_executable(lab_compare_records lab_compare_records.cpp)
  target_link_libraries(lab_compare_records PRIVATE clastic::hdf5)
  clastic_warnings(lab_compare_records)
  add_test(NAME app.lab_resume_bitwise
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DCOMPARE=$<TARGET_FILE:lab_compare_records>
                   -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/lab_resume.yaml -DEVERY=500
                   -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DNPFLAG=${MPIEXEC_NUMPROC_FLAG}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/lab_resume
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/lab_resume.cmake)
  set_tests_properties(app.lab_resume_bitwise PROPERTIES TIMEOUT 600 PROCESSORS 2)
endif()
