# app.yaml_huge_value_clipped: a scene whose contact.kn is a 10 MB word is an input error (exit
# 2) whose message names the key and shows the value's start and length, not all of it.
# Variables: EXE (clastic), WORK.
file(MAKE_DIRECTORY ${WORK})
string(REPEAT "x" 10000000 huge)
file(WRITE ${WORK}/huge.yaml "particles:\n  lo: [0, 0, 0]\n  hi: [0.01, 0.01, 0.01]\n"
           "  balls:\n    - [0.005, 0.005, 0.005, 0.001]\ncontact: {kn: ${huge}}\nrun: {steps: 1}\n")
execute_process(COMMAND ${EXE} dem run ${WORK}/huge.yaml -q -o ${WORK}/huge.h5
                RESULT_VARIABLE rc ERROR_VARIABLE err)
string(LENGTH "${err}" n)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "exit ${rc}, expected 2")
endif()
if(n GREATER 1000)
  message(FATAL_ERROR "the message is ${n} characters long")
endif()
string(FIND "${err}" "huge.yaml:6: contact.kn = 'xxxx" p1)
string(FIND "${err}" "... (10000000 characters)': not a number" p2)
if(p1 EQUAL -1 OR p2 EQUAL -1)
  message(FATAL_ERROR "the message lacks the key or the clipped value: ${err}")
endif()
file(REMOVE ${WORK}/huge.yaml)
