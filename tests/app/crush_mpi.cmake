# app.crush_mpi_one_vs_two_ranks: `clastic crush` of one input under mpirun -np 1 and -np 2,
# then crush_compare_records checks that the two records are bitwise the same.
# Variables: EXE (clastic), COMPARE (crush_compare_records), MPIEXEC, NPFLAG, INPUT, WORK.
file(MAKE_DIRECTORY ${WORK})
foreach(np 1 2)
  file(REMOVE ${WORK}/ranks_${np}.h5)
  # As root OpenMPI needs --allow-run-as-root; --oversubscribe lets 2 ranks share fewer cores.
  execute_process(COMMAND ${MPIEXEC} --allow-run-as-root --oversubscribe ${NPFLAG} ${np}
                          ${EXE} crush ${INPUT} -o ${WORK}/ranks_${np}.h5
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "clastic crush on ${np} rank(s): exit ${rc}\n${out}\n${err}")
  endif()
  message(STATUS "${np} rank(s):\n${err}")
endforeach()
execute_process(COMMAND ${COMPARE} ${WORK}/ranks_1.h5 ${WORK}/ranks_2.h5 1 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the records of 1 and 2 ranks differ:\n${err}")
endif()
