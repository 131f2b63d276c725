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
