# The run record end to end, with the executables (cmake -P):
#   1. a run without touchdown says so: landing_error_m null, "no touchdown" in words, exit 0 when
#      the mission expects no takeoff; --seed is recorded in the provenance; --mat writes logs.mat;
#   2. svf_verdict joins two halves through the FES's verdict code: the FES's own record read back
#      as both halves gives the FES's verdict (exit 0), an invalid half makes the run invalid (exit 3,
#      the reason named), a half from another mission's run is refused (exit 2 names the file), the
#      halves swapped are refused (exit 2 names the producer), halves of two runs are refused (exit 2
#      names both run ids), and a run folder without its record
#      (the process was killed) is an invalid run with a record that says so (exit 3).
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

# svf_verdict(VEHICLE_RUN FSW_RUN [ARGS...]) on ${mission}, the joined record in ${OUT}/join: rc, out, err.
macro(svf_verdict vrun frun)
  execute_process(COMMAND ${SVF_VERDICT} --mission ${mission} ${ARGN} --vehicle-run ${vrun} --fsw-run ${frun}
                          --out ${OUT}/join
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
endmacro()

# 2. svf_verdict on the FES record read back as both halves (same kind, same digest), each written
#    as its process would (producer).
file(MAKE_DIRECTORY ${OUT}/v ${OUT}/f ${OUT}/join)
string(REPLACE "\"producer\": \"fes\"" "\"producer\": \"vehicle_sim\"" sv "${s}")
string(REPLACE "\"producer\": \"fes\"" "\"producer\": \"flight_sw\"" sf "${s}")
file(WRITE ${OUT}/v/summary.json "${sv}")
file(WRITE ${OUT}/f/summary.json "${sf}")
svf_verdict(${OUT}/v ${OUT}/f --seed 3)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "svf_verdict on two valid halves: exit ${rc} (want 0): ${out} ${err}")
endif()
file(READ ${OUT}/join/summary.json j)
string(JSON pass GET "${j}" pass)
string(JSON le TYPE "${j}" landing_error_m)
if(NOT pass OR NOT le STREQUAL "NULL")
  message(FATAL_ERROR "joined record: pass ${pass}, landing_error_m ${le} (want true, null)")
endif()

# Halves of two runs (their run ids differ, all else the same): refused, naming both ids.
string(REPLACE "\"run_id\": null" "\"run_id\": \"0000000a-0000000b\"" sv_id "${sv}")
string(REPLACE "\"run_id\": null" "\"run_id\": \"0000000c-0000000d\"" sf_id "${sf}")
if(sv_id STREQUAL sv)
  message(FATAL_ERROR "the FES record has no \"run_id\": null to replace")
endif()
file(MAKE_DIRECTORY ${OUT}/v2 ${OUT}/f2)
file(WRITE ${OUT}/v2/summary.json "${sv_id}")
file(WRITE ${OUT}/f2/summary.json "${sf_id}")
svf_verdict(${OUT}/v2 ${OUT}/f2 --seed 3)
if(NOT rc EQUAL 2 OR NOT err MATCHES "halves are of two runs: vehicle_sim's record has run id 0000000a-0000000b, flight_sw's 0000000c-0000000d")
  message(FATAL_ERROR "svf_verdict with halves of two runs: exit ${rc} (want 2), said: ${out} ${err}")
endif()
# The same run id in both: judged, and the joined record carries it.
string(REPLACE "\"run_id\": null" "\"run_id\": \"0000000a-0000000b\"" sf_id "${sf}")
file(WRITE ${OUT}/f2/summary.json "${sf_id}")
svf_verdict(${OUT}/v2 ${OUT}/f2 --seed 3)
file(READ ${OUT}/join/summary.json j)
string(JSON jid GET "${j}" run_id)
if(NOT rc EQUAL 0 OR NOT jid STREQUAL "0000000a-0000000b")
  message(FATAL_ERROR "svf_verdict with halves of one run: exit ${rc} (want 0), run_id '${jid}': ${out} ${err}")
endif()

# The halves swapped: refused, naming who wrote each.
svf_verdict(${OUT}/f ${OUT}/v --seed 3)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--vehicle-run .*/f: the record was written by flight_sw, not vehicle_sim")
  message(FATAL_ERROR "svf_verdict with the halves swapped: exit ${rc} (want 2), said: ${out} ${err}")
endif()
# A run folder without its record (kill -9): invalid, a record naming the process, exit 3.
file(MAKE_DIRECTORY ${OUT}/killed)
svf_verdict(${OUT}/v ${OUT}/killed --seed 3)
if(NOT rc EQUAL 3 OR NOT out MATCHES "invalid run: flight_sw: no run record")
  message(FATAL_ERROR "svf_verdict with a half that left no record: exit ${rc} (want 3), said: ${out} ${err}")
endif()
file(READ ${OUT}/join/summary.json k)
string(JSON kind GET "${k}" invalid_kind)
if(NOT kind STREQUAL "no_record")
  message(FATAL_ERROR "the joined record of a killed process: invalid_kind '${kind}' (want no_record)")
endif()
# Halves of a run made with other inputs (here: without the --seed they were run with) are refused,
# naming the config digests, instead of being judged against the wrong mission.
svf_verdict(${OUT}/v ${OUT}/f)
if(NOT rc EQUAL 2 OR NOT err MATCHES "vehicle_sim ran with config digest .*, flight_sw ran with config digest .*another mission")
  message(FATAL_ERROR "svf_verdict against other inputs: exit ${rc} (want 2), said: ${out} ${err}")
endif()
# A folder that does not exist is a wrong argument, not a killed process.
svf_verdict(${OUT}/v ${OUT}/no_such_folder --seed 3)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no such run folder")
  message(FATAL_ERROR "svf_verdict with a missing folder: exit ${rc} (want 2), said: ${err}")
endif()

string(REPLACE "\"valid\": true" "\"valid\": false" bad "${sf}")
string(REPLACE "\"invalid_reason\": null" "\"invalid_reason\": \"link: peer lost\"" bad "${bad}")
file(WRITE ${OUT}/f/summary.json "${bad}")
svf_verdict(${OUT}/v ${OUT}/f --seed 3)
if(NOT rc EQUAL 3 OR NOT out MATCHES "INVALID: flight_sw: link: peer lost")
  message(FATAL_ERROR "svf_verdict with an invalid half: exit ${rc} (want 3), said: ${out} ${err}")
endif()

file(WRITE ${OUT}/f/summary.json "{\"run_kind\": \"FES\"}")
svf_verdict(${OUT}/v ${OUT}/f)
if(NOT rc EQUAL 2 OR NOT err MATCHES "f/summary.json: producer: missing")
  message(FATAL_ERROR "svf_verdict with a malformed half: exit ${rc} (want 2), said: ${err}")
endif()
message(STATUS "run record: null facts, provenance, logs.mat, svf_verdict join/swapped/killed/invalid/malformed all as required")
