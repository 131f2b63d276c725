# clastic_core: the small shared foundation (errors, declared parameters, YAML input, HDF5
# records, glossary, atomic files, log and progress, MPI batches of independent runs, version).
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE CLASTIC_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT CLASTIC_GIT_HASH)
  set(CLASTIC_GIT_HASH "unknown")
endif()
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)

add_library(clastic_core
  src/error.cpp src/params.cpp src/input.cpp src/glossary.cpp src/record.cpp src/files.cpp
  src/log.cpp src/mpi.cpp ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(clastic::core ALIAS clastic_core)
target_include_directories(clastic_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clastic_core PUBLIC yaml-cpp fmt::fmt PRIVATE clastic::hdf5 MPI::MPI_CXX)
set_target_properties(clastic_core PROPERTIES EXPORT_NAME core)
clastic_warnings(clastic_core)
install(TARGETS clastic_core EXPORT ClasticTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
