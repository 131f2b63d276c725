# clastic_dem: the DEM engine, grains and lab protocols. Depends on core only, never on deal.II.
file(GLOB CLASTIC_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(CLASTIC_DEM_SOURCES)
  add_library(clastic_dem ${CLASTIC_DEM_SOURCES})
  add_library(clastic::dem ALIAS clastic_dem)
  target_include_directories(clastic_dem PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(clastic_dem PUBLIC clastic::core Eigen3::Eigen OpenMP::OpenMP_CXX)
  set_target_properties(clastic_dem PROPERTIES EXPORT_NAME dem)
  clastic_warnings(clastic_dem)
  install(TARGETS clastic_dem EXPORT ClasticTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
