# Whole-program checks of the `clastic` executable: version, help, exit codes, generated docs.
set(CLASTIC_EXE $<TARGET_FILE:clastic>)

add_test(NAME app.version COMMAND ${CLASTIC_EXE} --version)
set_tests_properties(app.version PROPERTIES PASS_REGULAR_EXPRESSION "clastic [0-9]+\\.[0-9]+\\.[0-9]+")

add_test(NAME app.help COMMAND ${CLASTIC_EXE} --help)
set_tests_properties(app.help PROPERTIES PASS_REGULAR_EXPRESSION "params.*element-test.*crush.*dem.*bench")

# The benchmarks run from the repository alone (issue 17 item 4: granular20k's initial state is
# examples/bench/granular20k_initial.h5) and print their cost per contact and per bond (item 5).
add_test(NAME app.bench_dem_short
         COMMAND ${CLASTIC_EXE} bench dem --threads 1 --steps-a 200 --steps-b 100)
set_tests_properties(app.bench_dem_short PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "examples/bench/granular20k_initial.h5.*cost, phase A: .*ns per contact-step.*cost, phase B: .*share of the step")
add_test(NAME app.dem_pack_repacks_granular20k
         COMMAND ${CLASTIC_EXE} dem pack ${PROJECT_SOURCE_DIR}/examples/bench/granular20k_initial.h5
                 -o ${CMAKE_CURRENT_BINARY_DIR}/granular20k_repacked.h5)
set_tests_properties(app.dem_pack_repacks_granular20k PROPERTIES PASS_REGULAR_EXPRESSION
  "20000 balls, read back bitwise")
add_test(NAME app.bench_dem_effects_short
         COMMAND ${CLASTIC_EXE} bench dem-effects --warm 100 --steps 20 --repeats 1)
set_tests_properties(app.bench_dem_effects_short PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "granular20k after 100 steps of phase A \\(20000 balls.*energy ledger")
add_test(NAME app.bench_dem_bonded_short
         COMMAND ${CLASTIC_EXE} bench dem-bonded --sizes 5000 --threads 1 --steps 60)
set_tests_properties(app.bench_dem_bonded_short PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "ns/bond +ns/contact.*step .* ns per ball-step: bond pass .*by CPU time: .* ns per bond-step")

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

# Every declared key that is a glossary name has the glossary's unit, over the tables of
# `clastic params` (app/param_tables.cpp, compiled in here as in the executable).
clastic_test(test_app_params test_param_units.cpp ${PROJECT_SOURCE_DIR}/app/param_tables.cpp)
target_include_directories(test_app_params PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(test_app_params PRIVATE clastic::core clastic::constitutive CLI11::CLI11
                                              fmt::fmt)
foreach(lib clastic_dem clastic_fem clastic_calibration clastic_study)
  if(TARGET ${lib})
    target_link_libraries(test_app_params PRIVATE ${lib})
  endif()
endforeach()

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
  # Without an MPI launcher the two-rank part is left out: ctest then shows the test as skipped.
  set_tests_properties(app.lab_resume_bitwise PROPERTIES TIMEOUT 600 PROCESSORS 2
                       SKIP_REGULAR_EXPRESSION "SKIPPED: the two-rank part")
endif()

# `clastic calibrate` under mpirun -np 1 and -np 2 gives bitwise the same record: the starts run
# round-robin on the ranks and every rank gets every start's result (calibration/src/fit.cpp).
if(TARGET clastic_dem AND TARGET clastic_calibration AND MPIEXEC_EXECUTABLE)
  add_test(NAME app.calibrate_mpi_one_vs_two_ranks
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DCOMPARE=$<TARGET_FILE:lab_compare_records>
                   -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DNPFLAG=${MPIEXEC_NUMPROC_FLAG}
                   -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/calibrate_mpi.yaml
                   -DRECORD=${PROJECT_SOURCE_DIR}/tests/calibration/data/lab_demo.h5
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/calibrate_mpi
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_mpi.cmake)
  set_tests_properties(app.calibrate_mpi_one_vs_two_ranks PROPERTIES TIMEOUT 300 PROCESSORS 2)
endif()

# Bad command lines, inputs and output paths (docs/input-checks.md): exit code 2 for bad input,
# 1 for I/O, each with a message naming the option or file, the value and what is allowed.
function(clastic_expect_failure name rc expect)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DEXPECT_RC=${rc} "-DEXPECT=${expect}"
                   "-DARGS=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
set(CLASTIC_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
clastic_expect_failure(app.cli_parse_error_exit_2 2 "--bogus" params --bogus)
clastic_expect_failure(app.cli_bench_budget_not_finite 2 "--budget: 'inf' is not a finite number"
  bench constitutive --budget inf)
clastic_expect_failure(app.yaml_duplicate_key 2
  "duplicate_key.yaml:9: contact.kn: duplicate key (first given at line 8)"
  dem run ${CLASTIC_INPUTS}/duplicate_key.yaml -q)
if(TARGET clastic_dem)
  set(CRUSH_INPUT ${PROJECT_SOURCE_DIR}/examples/crush_flaws.yaml)
  set(N_GRAINS "allowed: [1, 1000000] (integer) (the bounds of crush.n_grains)")
  clastic_expect_failure(app.cli_crush_grains_negative 2
    "command line: --grains = '-5': out of range; ${N_GRAINS}" crush ${CRUSH_INPUT} -n -5)
  clastic_expect_failure(app.cli_crush_grains_zero 2
    "command line: --grains = '0': out of range; ${N_GRAINS}" crush ${CRUSH_INPUT} -n 0)
  clastic_expect_failure(app.cli_crush_grains_too_many 2
    "command line: --grains = '2000000': out of range; ${N_GRAINS}" crush ${CRUSH_INPUT} -n 2000000)
  clastic_expect_failure(app.cli_crush_speed_nan 2
    "command line: --platen-speed = 'nan': not a finite number; allowed: (0, inf)"
    crush ${CRUSH_INPUT} --platen-speed nan)
  clastic_expect_failure(app.cli_crush_threads_negative 2
    "command line: --threads = '-1': out of range; allowed: [0, 4096] (integer)"
    crush ${CRUSH_INPUT} -t -1)
  clastic_expect_failure(app.cli_dem_threads_not_a_number 2
    "command line: --threads = 'two': not a number"
    dem run ${CLASTIC_INPUTS}/two_balls.yaml -t two)
  clastic_expect_failure(app.dem_fixed_dt_above_critical 2
    "deposition_dt_too_large.yaml:18: time.dt = '6e-05': above the critical time step"
    dem run ${CLASTIC_INPUTS}/deposition_dt_too_large.yaml -q -o dt.h5)
  # /dev/null is a file: no process, root included, can make a folder under it.
  clastic_expect_failure(app.dem_unwritable_output 1
    "/dev/null/x.h5: cannot create the folder of the record (-o) (/dev/null): "
    dem run ${CLASTIC_INPUTS}/two_balls.yaml -q -o /dev/null/x.h5)
  clastic_expect_failure(app.dem_unwritable_snapshots 1
    "/dev/null/snap: cannot create the snapshot folder: "
    dem run ${CLASTIC_INPUTS}/two_balls.yaml -q -o snap.h5 --snapshots /dev/null/snap)
  add_test(NAME app.output_lock
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/output_lock.sh ${CLASTIC_EXE}
                   ${CLASTIC_INPUTS}/two_balls.yaml ${CMAKE_CURRENT_BINARY_DIR}/output_lock)
  set_tests_properties(app.output_lock PROPERTIES TIMEOUT 120)
  add_test(NAME app.yaml_huge_value_clipped
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/huge_value
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/huge_value.cmake)
  add_test(NAME app.dem_checkpoint_flipped_byte
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DMODE=dem
                   -DINPUT=${CLASTIC_INPUTS}/two_balls_checkpoint.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/flip_checkpoint
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/flip_byte.cmake)
  add_test(NAME app.sample_flipped_byte
           COMMAND ${CMAKE_COMMAND} -DEXE=${CLASTIC_EXE} -DMODE=sample
                   -DINPUT=${CLASTIC_INPUTS}/tiny_lab.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/flip_sample
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/flip_byte.cmake)
  clastic_expect_failure(app.lab_unwritable_save_sample 1
    "/dev/null/s.sample: cannot create the folder of the sample file (--save-sample) (/dev/null): "
    lab ${CMAKE_CURRENT_SOURCE_DIR}/lab_resume.yaml -q -o lab.h5 --save-sample /dev/null/s.sample)
endif()
