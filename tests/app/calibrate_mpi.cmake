# app.calibrate_mpi_one_vs_two_ranks: `clastic calibrate` of one input under mpirun -np 1 and
# -np 2, then lab_compare_records checks that the two records are bitwise the same (every
# dataset and attribute but wall-clock and invocation facts).
# Variables: EXE (clastic), COMPARE (lab_compare_records), MPIEXEC, NPFLAG, INPUT, RECORD, WORK.
file(MAKE_DIRECTORY ${WORK})
foreach(np 1 2)
  file(REMOVE ${WORK}/ranks_${np}.h5)
  execute_process(COMMAND ${MPIEXEC} --allow-run-as-root --oversubscribe ${NPFLAG} ${np}
                          ${EXE} calibrate ${INPUT} --run demo=${RECORD} -o ${WORK}/ranks_${np}.h5
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "clastic calibrate on ${np} rank(s): exit ${rc}\n${out}\n${err}")
  endif()
  message(STATUS "${np} rank(s):\n${out}${err}")
  # The log names the rank count: two ranks really ran (not two copies of one).
  if(NOT out MATCHES "x ${np} MPI rank" AND NOT err MATCHES "x ${np} MPI rank")
    message(FATAL_ERROR "clastic calibrate under -np ${np} does not report ${np} rank(s)")
  endif()
endforeach()
execute_process(COMMAND ${COMPARE} ${WORK}/ranks_1.h5 ${WORK}/ranks_2.h5
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the records of 1 and 2 ranks differ:\n${out}${err}")
endif()
