# app.dem_resume_bitwise: `clastic dem run` of a scene that checkpoints every 1000 of its 3000
# steps, on one thread (record A; its last checkpoint is at step 2000), then a second run that
# resumes that checkpoint on two threads (record B): dem_compare_records checks that A and B
# are bitwise the same, that bonds broke on both sides of the checkpoint (so the histories
# crossed it), and the test that the second run did resume there (its log line).
# Variables: EXE (clastic), COMPARE (dem_compare_records), INPUT, WORK.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${EXE} dem run ${INPUT} -o ${WORK}/a.h5 --checkpoint ${WORK}/a.ckpt
                        --threads 1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "uninterrupted run: exit ${rc}\n${out}\n${err}")
endif()
if(NOT EXISTS ${WORK}/a.ckpt)
  message(FATAL_ERROR "the run wrote no checkpoint")
endif()
execute_process(COMMAND ${EXE} dem run ${INPUT} -o ${WORK}/b.h5 --resume ${WORK}/a.ckpt
                        --threads 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "resumed run: exit ${rc}\n${out}\n${err}")
endif()
if(NOT "${out}${err}" MATCHES "resumed .* at step 2000")
  message(FATAL_ERROR "the second run did not resume at step 2000:\n${out}\n${err}")
endif()
execute_process(COMMAND ${COMPARE} ${WORK}/a.h5 ${WORK}/b.h5 2000
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "resumed and uninterrupted records differ:\n${err}")
endif()
