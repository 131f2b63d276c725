# `cmake --install` puts the clastic executable, the module libraries, their headers and a
# find_package(Clastic) config (targets clastic::core, clastic::constitutive, ...).
include(CMakePackageConfigHelpers)
install(EXPORT ClasticTargets NAMESPACE clastic:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Clastic)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ClasticConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ClasticConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Clastic)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ClasticConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ClasticConfig.cmake ${PROJECT_BINARY_DIR}/ClasticConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Clastic)
