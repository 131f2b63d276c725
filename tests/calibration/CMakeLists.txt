# Calibration tests (calibration/): every test_*.cpp here joins one program.
if(TARGET clastic_calibration)
  file(GLOB CLASTIC_CALIBRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
  clastic_test(test_calibration ${CLASTIC_CALIBRATION_TESTS})
  target_link_libraries(test_calibration PRIVATE clastic::calibration clastic::hdf5)
  target_compile_definitions(test_calibration PRIVATE
    CLASTIC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endif()
