# clastic_dem: the DEM engine, grains and lab protocols. Depends on core only, never on deal.II.
file(GLOB CLASTIC_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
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

# The step loop is arithmetic-bound: let the compiler use the host's vector units. Results do
# not change with it: -ffp-contract=off forbids fused multiply-adds (GCC contracts by default,
# even in ISO mode), so every build rounds the same way.
option(CLASTIC_DEM_NATIVE "Compile the DEM engine for the host CPU (-march=native)" ON)
if(TARGET clastic_dem AND CLASTIC_DEM_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native CLASTIC_HAS_MARCH_NATIVE)
  if(CLASTIC_HAS_MARCH_NATIVE)
    target_compile_options(clastic_dem PRIVATE -march=native)
  endif()
endif()
# -fno-math-errno: sqrt need not set errno, so the batched contact law vectorises (results
# unchanged: sqrt is correctly rounded either way; nothing here reads errno).
if(TARGET clastic_dem)
  target_compile_options(clastic_dem PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off -fno-math-errno>)
endif()
