# Rerun from the run folder: config.resolved.yaml is a valid mission file that flies the run again,
# bit for bit. Included by CMakeLists.txt (adds the test) and run as its script (cmake -P).
#   A: fes --mission MISSION --set ... --seed 7     B: fes --mission A/config.resolved.yaml
#   C: fes --mission B/config.resolved.yaml
# Passes iff A and B have the same command_digest and steps, the same CSV logs, plans.json and code
# files byte for byte, A's resolved config holds the overrides, and A's, B's and C's
# config.resolved.yaml / vehicle.resolved.yaml are equal apart from their provenance comments.
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME mission:rerun_resolved_fig9c
           COMMAND ${CMAKE_COMMAND}
                   -DFES=$<TARGET_FILE:fes>
                   -DMISSION=${CMAKE_SOURCE_DIR}/config/missions/fig9c_retarget_engine_fault.yaml
                   -DOUT=${CMAKE_BINARY_DIR}/out/rerun
                   -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(mission:rerun_resolved_fig9c PROPERTIES LABELS mission TIMEOUT 360)
  return()
endif()

set(overrides --set faults.1.t_s=34 --set "environment.wind.steady_I_mps=[0, 0.3, 0]" --seed 7)
set(expected "seed: 7" "t_s: 34" "steady_I_mps: [0, 0.3, 0]")
file(REMOVE_RECURSE ${OUT})

function(fly run mission)
  execute_process(COMMAND ${FES} --mission ${mission} --out ${OUT}/${run} --no-plot ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 AND NOT rc EQUAL 1)
    message(FATAL_ERROR "fes run ${run} (${mission} ${ARGN}) failed to run (exit ${rc}): ${err}")
  endif()
  file(READ ${OUT}/${run}/summary.json summary)
  string(JSON digest GET "${summary}" command_digest)
  # Steps: details.steps in the run record (top-level `steps` before it); NOTFOUND in neither.
  string(JSON steps ERROR_VARIABLE no_steps GET "${summary}" details steps)
  if(no_steps)
    string(JSON steps ERROR_VARIABLE no_steps GET "${summary}" steps)
  endif()
  set(digest_${run} ${digest} PARENT_SCOPE)
  set(steps_${run} ${steps} PARENT_SCOPE)
endfunction()

# The resolved files without their provenance comments.
function(resolved run)
  foreach(f config vehicle)
    file(STRINGS ${OUT}/${run}/${f}.resolved.yaml lines REGEX "^[^#]")
    set(${f}_${run} "${lines}" PARENT_SCOPE)
  endforeach()
endfunction()

fly(a ${MISSION} ${overrides})
fly(b ${OUT}/a/config.resolved.yaml)
fly(c ${OUT}/b/config.resolved.yaml)
foreach(run a b c)
  resolved(${run})
endforeach()

if(digest_a STREQUAL "")
  message(FATAL_ERROR "empty command_digest")
endif()
if(NOT digest_a STREQUAL digest_b OR NOT steps_a EQUAL steps_b)
  message(FATAL_ERROR "rerun differs: digest ${digest_a} (${steps_a} steps) from ${MISSION}, "
                      "${digest_b} (${steps_b} steps) from ${OUT}/a/config.resolved.yaml")
endif()
if(NOT digest_b STREQUAL digest_c)
  message(FATAL_ERROR "second rerun differs: ${digest_b} vs ${digest_c}")
endif()
foreach(f config vehicle)
  if(NOT "${${f}_a}" STREQUAL "${${f}_b}" OR NOT "${${f}_b}" STREQUAL "${${f}_c}")
    message(FATAL_ERROR "${f}.resolved.yaml differs between runs a, b, c (apart from comments): "
                        "diff ${OUT}/a/${f}.resolved.yaml ${OUT}/b/${f}.resolved.yaml")
  endif()
endforeach()
# The logs of the rerun are the run's, byte for byte (no wall-clock figure in them: solve times live
# in summary.json), and each log has its code names beside it.
foreach(f log.csv flight_log.csv events.csv plans.json log.codes.json flight_log.codes.json)
  file(SHA256 ${OUT}/a/${f} ha)
  file(SHA256 ${OUT}/b/${f} hb)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "${f} of the rerun differs from the run's: diff ${OUT}/a/${f} ${OUT}/b/${f}")
  endif()
endforeach()
if(EXISTS ${OUT}/a/plot.err)
  message(FATAL_ERROR "${OUT}/a/plot.err exists although nothing was plotted")
endif()
# The overrides reached the resolved file (and so the rerun).
foreach(text IN LISTS expected ITEMS "vehicle: vehicle.resolved.yaml")
  string(FIND "${config_a}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${OUT}/a/config.resolved.yaml lacks '${text}'")
  endif()
endforeach()
file(STRINGS ${OUT}/a/config.resolved.yaml provenance REGEX "^# overrides:")
message(STATUS "rerun bit for bit: command_digest ${digest_a}, ${steps_a} steps; ${provenance}")
