# clastic_fem: the continuum solver on deal.II 9.4 (docs/fem.md). Depends on clastic_constitutive
# (the material law, called at the quadrature points) and deal.II; deal.II never leaks into the
# constitutive library. Sources are globbed; deal.II headers are heavy, so they live in a few
# translation units only (src/solver_*.cpp, src/geometry.cpp).
file(GLOB CLASTIC_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clastic_fem ${CLASTIC_FEM_SOURCES})
add_library(clastic::fem ALIAS clastic_fem)
target_include_directories(clastic_fem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clastic_fem PUBLIC clastic::constitutive clastic::core MPI::MPI_CXX
                                  PRIVATE clastic::hdf5 ${DEAL_II_TARGET_RELEASE})
# deal.II (Release flavour, with Trilinos, p4est and MPI) is PRIVATE: the public headers in
# include/clastic/fem are free of it. DEAL_II_SETUP_TARGET is not used because it forces
# -std=c++17 on the target; the include list is taken without /usr/include, which must not be
# a -isystem directory (it breaks #include_next in the C++ library headers).
set(CLASTIC_DEAL_II_INCLUDES ${DEAL_II_INCLUDE_DIRS})
list(REMOVE_ITEM CLASTIC_DEAL_II_INCLUDES /usr/include)
target_include_directories(clastic_fem SYSTEM PRIVATE ${CLASTIC_DEAL_II_INCLUDES})
target_compile_definitions(clastic_fem PUBLIC CLASTIC_HAVE_FEM)
set_target_properties(clastic_fem PROPERTIES EXPORT_NAME fem)
clastic_warnings(clastic_fem)
install(TARGETS clastic_fem EXPORT ClasticTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
