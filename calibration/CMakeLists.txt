# clastic_calibration: fits the registered material models (constitutive/model.hpp) to DEM
# laboratory records and element-test records with NLopt, the element-test driver as the forward
# model (docs/calibration.md). Links core and constitutive; reads DEM records through core's
# record reader and never links dem or deal.II.
find_package(NLopt CONFIG QUIET)
if(NOT NLopt_FOUND)
  message(STATUS "NLopt not found: clastic calibrate is not built (apt-get install libnlopt-cxx-dev)")
  return()
endif()
file(GLOB CLASTIC_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clastic_calibration ${CLASTIC_CALIBRATION_SOURCES})
add_library(clastic::calibration ALIAS clastic_calibration)
target_include_directories(clastic_calibration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clastic_calibration PUBLIC clastic::core clastic::constitutive
                                          PRIVATE NLopt::nlopt)
target_compile_definitions(clastic_calibration PUBLIC CLASTIC_HAVE_CALIBRATION)
set_target_properties(clastic_calibration PROPERTIES EXPORT_NAME calibration)
clastic_warnings(clastic_calibration)
install(TARGETS clastic_calibration EXPORT ClasticTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
