# DEM tests: every test_*.cpp here joins one program.
file(GLOB CLASTIC_DEM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(CLASTIC_DEM_TESTS AND TARGET clastic_dem)
  clastic_test(test_dem ${CLASTIC_DEM_TESTS})
  target_link_libraries(test_dem PRIVATE clastic::dem)
  target_compile_definitions(test_dem PRIVATE
    CLASTIC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CLASTIC_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endif()
