# One GoogleTest program per module; ctest runs them all (README: the test command).
function(clastic_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  clastic_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

clastic_test(test_core core/test_params.cpp core/test_record.cpp)
target_link_libraries(test_core PRIVATE clastic::core clastic::hdf5)

foreach(module constitutive dem fem calibration app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
