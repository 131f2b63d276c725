# app.dem_checkpoint_flipped_byte: `clastic dem run` writes a checkpoint; one bit of the byte in
# its middle is flipped (dd, in place); resuming from it must fail with exit 1 and a message
# naming the file as corrupt (docs/input-checks.md), where it once resumed a different state.
# Variables: EXE (clastic), INPUT (a scene that checkpoints), WORK.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${EXE} dem run ${INPUT} -q -o ${WORK}/a.h5 --checkpoint ${WORK}/a.ckpt
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/a.ckpt)
  message(FATAL_ERROR "the run wrote no checkpoint (exit ${rc}): ${err}")
endif()
file(SIZE ${WORK}/a.ckpt size)
math(EXPR at "${size} / 2")
file(READ ${WORK}/a.ckpt hex OFFSET ${at} LIMIT 1 HEX)
math(EXPR byte "(0x${hex}) ^ 1")
math(EXPR o1 "${byte} / 64")
math(EXPR o2 "(${byte} / 8) % 8")
math(EXPR o3 "${byte} % 8")
execute_process(COMMAND sh -c "printf '\\${o1}${o2}${o3}' | dd of=${WORK}/a.ckpt bs=1 seek=${at} conv=notrunc status=none"
                RESULT_VARIABLE rc)
file(READ ${WORK}/a.ckpt hex2 OFFSET ${at} LIMIT 1 HEX)
file(SIZE ${WORK}/a.ckpt size2)
if(NOT rc EQUAL 0 OR hex2 STREQUAL hex OR NOT size2 EQUAL size)
  message(FATAL_ERROR "could not flip byte ${at} (${hex} -> ${hex2}, size ${size} -> ${size2})")
endif()
execute_process(COMMAND ${EXE} dem run ${INPUT} -q -o ${WORK}/b.h5 --resume ${WORK}/a.ckpt
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "resume from the altered checkpoint: exit ${rc}, expected 1\n${err}")
endif()
string(FIND "${err}" "${WORK}/a.ckpt: checkpoint corrupt (FNV-1a 64 checksum" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "the message does not name the corrupt checkpoint: ${err}")
endif()
if(EXISTS ${WORK}/b.h5)
  message(FATAL_ERROR "a record was written from the altered checkpoint")
endif()
