# The C++ sources follow .clang-format (Debian 12's clang-format 14, installed by .ci/install-deps;
# another version may format differently).
find_program(CLASTIC_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(CLASTIC_CLANG_FORMAT)
  add_test(NAME format.clang_format
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${CLASTIC_CLANG_FORMAT}
                   ${PROJECT_SOURCE_DIR})
else()
  message(STATUS "clang-format not found: format.clang_format is not registered "
                 "(.ci/install-deps installs it)")
endif()
