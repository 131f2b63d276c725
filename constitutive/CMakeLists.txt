# clastic_constitutive: material-point models, integrators and the element-test driver.
# Depends on core and Eigen only; deal.II lives in constitutive/fem (clastic_fem).
file(GLOB CLASTIC_CONSTITUTIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clastic_constitutive ${CLASTIC_CONSTITUTIVE_SOURCES})
add_library(clastic::constitutive ALIAS clastic_constitutive)
target_include_directories(clastic_constitutive PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clastic_constitutive PUBLIC clastic::core Eigen3::Eigen)
set_target_properties(clastic_constitutive PROPERTIES EXPORT_NAME constitutive)
clastic_warnings(clastic_constitutive)
install(TARGETS clastic_constitutive EXPORT ClasticTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(CLASTIC_WITH_FEM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()

if(CLASTIC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
