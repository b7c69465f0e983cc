# Runs FES twice on MISSION and fails unless both summary.json have the same command_digest.
# Usage: cmake -DFES=... -DMISSION=... -DOUT=... -P determinism.cmake
foreach(run a b)
  execute_process(COMMAND ${FES} --mission ${MISSION} --out ${OUT}/${run} --no-plot
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0 AND NOT rc EQUAL 1)
    message(FATAL_ERROR "fes run ${run} failed to run (exit ${rc})")
  endif()
  file(READ ${OUT}/${run}/summary.json summary_${run})
  string(JSON digest_${run} GET "${summary_${run}}" command_digest)
  string(JSON steps_${run} GET "${summary_${run}}" commands)
endforeach()
if(NOT digest_a STREQUAL digest_b OR NOT steps_a EQUAL steps_b)
  message(FATAL_ERROR "not deterministic: digest ${digest_a} (${steps_a} steps) vs ${digest_b} (${steps_b} steps)")
endif()
if(digest_a STREQUAL "")
  message(FATAL_ERROR "empty command_digest")
endif()
message(STATUS "deterministic: command_digest ${digest_a}, ${steps_a} steps")
