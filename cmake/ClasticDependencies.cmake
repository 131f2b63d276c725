# Third-party packages, all from Debian 12.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# deal.II links the OpenMPI build of HDF5; every Clastic target uses that same flavour so a
# program never holds two HDF5 libraries.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "Clastic needs the OpenMPI flavour of HDF5 (libhdf5-openmpi-dev), found "
                      "${HDF5_C_LIBRARIES}; deal.II links that flavour and two HDF5 libraries "
                      "must not meet in one program.")
endif()
find_package(MPI REQUIRED COMPONENTS C CXX)

if(NOT TARGET clastic::hdf5)
  add_library(clastic_hdf5 INTERFACE)
  target_include_directories(clastic_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(clastic_hdf5 INTERFACE ${HDF5_C_LIBRARIES} MPI::MPI_C)
  target_compile_definitions(clastic_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})
  add_library(clastic::hdf5 ALIAS clastic_hdf5)
endif()

find_package(NLopt QUIET)

if(CLASTIC_WITH_FEM)
  find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
  if(NOT deal.II_FOUND)
    message(FATAL_ERROR "CLASTIC_WITH_FEM is ON but deal.II 9.4 was not found "
                        "(apt-get install libdeal.ii-dev), or configure with -DCLASTIC_WITH_FEM=OFF")
  endif()
endif()

if(CLASTIC_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CLASTIC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
