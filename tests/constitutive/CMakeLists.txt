# Material-point and element-test tests: every test_*.cpp here joins one program.
file(GLOB CLASTIC_CONSTITUTIVE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(CLASTIC_CONSTITUTIVE_TESTS)
  clastic_test(test_constitutive ${CLASTIC_CONSTITUTIVE_TESTS})
  target_link_libraries(test_constitutive PRIVATE clastic::constitutive)
  target_compile_definitions(test_constitutive PRIVATE
    CLASTIC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endif()
