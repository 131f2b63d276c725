cmake_minimum_required(VERSION 3.25)
# C is enabled because CMake's FindHDF5 needs it.
project(Clastic VERSION 0.1.0 DESCRIPTION "DEM of crushable soils linked to continuum plasticity"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(BUILD_SHARED_LIBS "Build the module libraries as shared libraries" ON)
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLASTIC_WITH_FEM "Build the deal.II continuum solver (constitutive/fem)" ON)
option(CLASTIC_BUILD_TESTS "Build the test suite" ON)
option(CLASTIC_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)

include(cmake/ClasticWarnings.cmake)
include(cmake/ClasticSanitize.cmake)
include(cmake/ClasticDependencies.cmake)

# Module graph (acyclic, see docs/architecture.md):
#   core <- constitutive <- fem (deal.II)
#   core <- dem
#   core, constitutive <- calibration
#   all <- app (the `clastic` executable)
#   tools: `clastic-plot` (Python, reads the records; docs/plotting.md), `clastic-upgrade-records`
add_subdirectory(core)
add_subdirectory(constitutive)
add_subdirectory(dem)
add_subdirectory(calibration)
add_subdirectory(study)
add_subdirectory(app)
add_subdirectory(tools)

if(CLASTIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/ClasticInstall.cmake)
