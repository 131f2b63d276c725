# Run EXE ARGS; require exit code EXPECT_RC and that stderr contains EXPECT.
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT rc EQUAL ${EXPECT_RC})
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}\nstderr: ${err}\nstdout: ${out}")
endif()
string(FIND "${err}" "${EXPECT}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "stderr lacks the expected message\n  expected: ${EXPECT}\n  got: ${err}")
endif()
