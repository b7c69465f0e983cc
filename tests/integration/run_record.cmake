# The run record end to end, with the executables (cmake -P):
#   1. a run without touchdown says so: landing_error_m null, "no touchdown" in words, exit 0 when
#      the mission expects no takeoff; --seed is recorded in the provenance; --mat writes logs.mat;
#   2. svf_verdict joins two halves through the FES's verdict code: the FES's own record read back
#      as both halves gives the FES's verdict (exit 0), an invalid half makes the run invalid (exit 3,
#      the reason named), a half from another mission's run is refused (exit 2 names the file).
# Usage: cmake -DFES=... -DSVF_VERDICT=... -DSRC=... -DOUT=... -P run_record.cmake
file(REMOVE_RECURSE ${OUT})
set(mission ${SRC}/config/missions/no_trajectory.yaml)
execute_process(COMMAND ${FES} --mission ${mission} --out ${OUT}/fes --no-plot --mat --seed 3
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fes exit ${rc} (want 0): ${out} ${err}")
endif()
if(NOT out MATCHES "no touchdown")
  message(FATAL_ERROR "fes does not say 'no touchdown': ${out}")
endif()
file(READ ${OUT}/fes/summary.json s)
string(JSON le TYPE "${s}" landing_error_m)
string(JSON td TYPE "${s}" sim touchdown)
string(JSON vz TYPE "${s}" touchdown_vz_mps)
if(NOT le STREQUAL "NULL" OR NOT td STREQUAL "NULL" OR NOT vz STREQUAL "NULL")
  message(FATAL_ERROR "absent facts must be null: landing_error_m ${le}, sim.touchdown ${td}, touchdown_vz_mps ${vz}")
endif()
string(JSON ov GET "${s}" provenance overrides 0)
if(NOT ov STREQUAL "--seed 3")
  message(FATAL_ERROR "provenance.overrides[0] is '${ov}', want '--seed 3'")
endif()
if(NOT EXISTS ${OUT}/fes/logs.mat)
  message(FATAL_ERROR "--mat wrote no logs.mat")
endif()

# 2. svf_verdict on the FES record read back as both halves (same kind, same digest).
file(MAKE_DIRECTORY ${OUT}/v ${OUT}/f ${OUT}/join)
file(WRITE ${OUT}/v/summary.json "${s}")
file(WRITE ${OUT}/f/summary.json "${s}")
execute_process(COMMAND ${SVF_VERDICT} --mission ${mission} --seed 3 --vehicle-run ${OUT}/v
                        --fsw-run ${OUT}/f --out ${OUT}/join
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "svf_verdict on two valid halves: exit ${rc} (want 0): ${out} ${err}")
endif()
file(READ ${OUT}/join/summary.json j)
string(JSON pass GET "${j}" pass)
string(JSON le TYPE "${j}" landing_error_m)
if(NOT pass OR NOT le STREQUAL "NULL")
  message(FATAL_ERROR "joined record: pass ${pass}, landing_error_m ${le} (want true, null)")
endif()

string(REPLACE "\"valid\": true" "\"valid\": false" bad "${s}")
string(REPLACE "\"invalid_reason\": null" "\"invalid_reason\": \"link: peer lost\"" bad "${bad}")
file(WRITE ${OUT}/f/summary.json "${bad}")
execute_process(COMMAND ${SVF_VERDICT} --mission ${mission} --vehicle-run ${OUT}/v --fsw-run ${OUT}/f
                        --out ${OUT}/join
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT out MATCHES "INVALID: flight_sw: link: peer lost")
  message(FATAL_ERROR "svf_verdict with an invalid half: exit ${rc} (want 3), said: ${out} ${err}")
endif()

file(WRITE ${OUT}/f/summary.json "{\"run_kind\": \"FES\"}")
execute_process(COMMAND ${SVF_VERDICT} --mission ${mission} --vehicle-run ${OUT}/v --fsw-run ${OUT}/f
                        --out ${OUT}/join
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "f/summary.json: producer: missing")
  message(FATAL_ERROR "svf_verdict with a malformed half: exit ${rc} (want 2), said: ${err}")
endif()
message(STATUS "run record: null facts, provenance, logs.mat, svf_verdict join/invalid/malformed all as required")
