# app.dem_checkpoint_flipped_byte (MODE dem): `clastic dem run` writes a checkpoint;
# app.sample_flipped_byte (MODE sample): `clastic lab --save-sample` writes a sample file. One bit
# of the byte in the file's middle is flipped (dd, in place); resuming from the checkpoint, or a
# lab run on the sample file, must fail with exit 1 and a message naming the file as corrupt
# (docs/input-checks.md), where the build before went on with exit 0.
# Variables: EXE (clastic), MODE, INPUT (a scene that checkpoints, or a lab input), WORK.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
if(MODE STREQUAL "dem")
  set(target ${WORK}/a.ckpt)
  set(what "checkpoint")
  execute_process(COMMAND ${EXE} dem run ${INPUT} -q -o ${WORK}/a.h5 --checkpoint ${target}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
else()
  set(target ${WORK}/a.sample)
  set(what "sample file")
  execute_process(COMMAND ${EXE} lab ${INPUT} -q -o ${WORK}/a.h5 --save-sample ${target}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  file(WRITE ${WORK}/from_sample.yaml "sample: {file: ${target}}\n"
             "stages:\n  - {type: oedometer, stop: {axial_strain: 0.001, max_steps: 10}}\n")
endif()
if(NOT rc EQUAL 0 OR NOT EXISTS ${target})
  message(FATAL_ERROR "no ${what} written (exit ${rc}): ${err}")
endif()
file(SIZE ${target} size)
math(EXPR at "${size} / 2")
file(READ ${target} hex OFFSET ${at} LIMIT 1 HEX)
math(EXPR byte "(0x${hex}) ^ 1")
math(EXPR o1 "${byte} / 64")
math(EXPR o2 "(${byte} / 8) % 8")
math(EXPR o3 "${byte} % 8")
execute_process(COMMAND sh -c "printf '\\${o1}${o2}${o3}' | dd of=${target} bs=1 seek=${at} conv=notrunc status=none"
                RESULT_VARIABLE rc)
file(READ ${target} hex2 OFFSET ${at} LIMIT 1 HEX)
file(SIZE ${target} size2)
if(NOT rc EQUAL 0 OR hex2 STREQUAL hex OR NOT size2 EQUAL size)
  message(FATAL_ERROR "could not flip byte ${at} (${hex} -> ${hex2}, size ${size} -> ${size2})")
endif()
if(MODE STREQUAL "dem")
  execute_process(COMMAND ${EXE} dem run ${INPUT} -q -o ${WORK}/b.h5 --resume ${target}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
else()
  execute_process(COMMAND ${EXE} lab ${WORK}/from_sample.yaml -q -o ${WORK}/b.h5
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
endif()
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "a run on the altered ${what}: exit ${rc}, expected 1\n${err}")
endif()
string(FIND "${err}" "${target}: ${what} corrupt (FNV-1a 64 checksum" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "the message does not name the corrupt ${what}: ${err}")
endif()
if(EXISTS ${WORK}/b.h5)
  message(FATAL_ERROR "a record was written from the altered ${what}")
endif()
