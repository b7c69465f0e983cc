# FES-vs-SVF equivalence: lockstep over UDP and over a pty pair must equal the FES bit for bit;
# real time must land within stated tolerances (see equivalence.sh). Names contain "equivalence".
set(_missions fig9a_nominal_3d fig9b_retarget fig9c_retarget_engine_fault fig9d_wind_gust)
set(_port 47300)
foreach(m IN LISTS _missions)
  foreach(l IN ITEMS udp pty)
    add_test(NAME equivalence:${m}:lockstep_${l}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/equivalence.sh ${CMAKE_BINARY_DIR}/bin
                     config/missions/${m}.yaml ${l} lockstep ${_port}
                     ${CMAKE_BINARY_DIR}/equivalence/${m}_${l}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(equivalence:${m}:lockstep_${l} PROPERTIES LABELS "equivalence;svf" TIMEOUT 300)
    math(EXPR _port "${_port} + 2")
  endforeach()
endforeach()
# Real time: one mission (the demo's), UDP; timing is not asserted (shared, non-RT machine).
add_test(NAME equivalence:fig9c_retarget_engine_fault:realtime_udp
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/equivalence.sh ${CMAKE_BINARY_DIR}/bin
                 config/missions/fig9c_retarget_engine_fault.yaml udp realtime ${_port}
                 ${CMAKE_BINARY_DIR}/equivalence/fig9c_realtime
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(equivalence:fig9c_retarget_engine_fault:realtime_udp PROPERTIES
                     LABELS "equivalence;svf;realtime" TIMEOUT 400 RUN_SERIAL TRUE)

# Faults of the facility: peer killed (UDP silence, pty hang-up) and schema mismatch.
foreach(c IN ITEMS kill_fsw_udp kill_sim_pty schema_mismatch)
  add_test(NAME svf_faults:${c}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/facility_faults.sh ${CMAKE_BINARY_DIR}/bin ${c} ${_port}
                   ${CMAKE_BINARY_DIR}/svf_faults/${c}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(svf_faults:${c} PROPERTIES LABELS "svf" TIMEOUT 120)
  math(EXPR _port "${_port} + 2")
endforeach()

# The real-time link under garbage, stalls and pty byte noise, and record/replay
# (link_faults.sh). udp_spoof sends garbage with the peer's source address through a raw socket; a
# case without CAP_NET_RAW is skipped (exit 77). Not in the module table: a test tool, no DEPS.
add_executable(udp_spoof udp_spoof.cpp)
target_link_libraries(udp_spoof PRIVATE fsvf_common)  # --version: the build's revision
fsvf_target_defaults(udp_spoof)
foreach(c IN ITEMS garbage_udp_1x garbage_udp_10x garbage_udp_bursts stall_sim stall_fsw pty_noise record_replay options)
  add_test(NAME svf_link:${c}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/link_faults.sh ${CMAKE_BINARY_DIR}/bin ${c} ${_port}
                   ${CMAKE_BINARY_DIR}/svf_link/${c}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(svf_link:${c} PROPERTIES LABELS "svf" TIMEOUT 180 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
  math(EXPR _port "${_port} + 2")
endforeach()

# The real-time link under attack (link_attacks.sh): link_mitm sits between the two processes over
# UDP and replays, reorders and forges frames; processes are held or killed. A test tool, no DEPS in
# the module table.
add_executable(link_mitm link_mitm.cpp)
target_link_libraries(link_mitm PRIVATE fsvf_link)
fsvf_target_defaults(link_mitm)
foreach(c IN ITEMS replay_commands sequence stale_frames holds_stall holds_proxy kill9_fsw kill9_sim)
  add_test(NAME svf_attack:${c}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/link_attacks.sh ${CMAKE_BINARY_DIR}/bin ${c} ${_port}
                   ${CMAKE_BINARY_DIR}/svf_attack/${c}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(svf_attack:${c} PROPERTIES LABELS "svf" TIMEOUT 180 RUN_SERIAL TRUE)
  math(EXPR _port "${_port} + 4")
endforeach()

# Live progress of SVF runs through scripts/svf (progress.sh): real time and lockstep, --quiet.
add_test(NAME svf:progress
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/progress.sh ${CMAKE_BINARY_DIR}/bin ${_port} ${CMAKE_BINARY_DIR}/svf_progress
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(svf:progress PROPERTIES LABELS "svf" TIMEOUT 180 RUN_SERIAL TRUE)

# The run id (run_id.sh): both halves of a run record the id agreed in the handshake; svf_verdict
# refuses halves of two runs of the same mission.
math(EXPR _port "${_port} + 2")
add_test(NAME svf:run_id_halves
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_id.sh ${CMAKE_BINARY_DIR}/bin ${_port} ${CMAKE_BINARY_DIR}/svf_run_id
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(svf:run_id_halves PROPERTIES LABELS "svf" TIMEOUT 180)
