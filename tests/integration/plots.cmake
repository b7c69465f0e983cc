# Run plots: fly a short FES mission with a retarget and an engine fault, then draw timeseries.png and
# trajectory.png from its run folder and from the same files laid out as an SVF run folder.
# Included from CMakeLists.txt (registers the test) and run with -P (the test itself).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  add_test(NAME plots:timeseries_fig9c
           COMMAND ${CMAKE_COMMAND}
                   -DFES=$<TARGET_FILE:fes>
                   -DMISSION=${CMAKE_SOURCE_DIR}/config/missions/fig9c_retarget_engine_fault.yaml
                   -DSCRIPTS=${CMAKE_SOURCE_DIR}/scripts
                   -DOUT=${CMAKE_BINARY_DIR}/out/plots
                   -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(plots:timeseries_fig9c PROPERTIES LABELS "mission;plots" TIMEOUT 300)
  return()
endif()

set(PY /usr/bin/python3)
file(REMOVE_RECURSE ${OUT})
set(fes_dir ${OUT}/fes)
execute_process(COMMAND ${FES} --mission ${MISSION} --out ${fes_dir} --no-plot
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fes exited ${rc} on ${MISSION}")
endif()

# A PNG of plausible size: the signature, an IHDR of at least 600 x 600 px, and more than 40 kB.
function(check_png file)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "${file}: not written")
  endif()
  file(SIZE ${file} size)
  file(READ ${file} sig LIMIT 8 HEX)
  file(READ ${file} w OFFSET 16 LIMIT 4 HEX)
  file(READ ${file} h OFFSET 20 LIMIT 4 HEX)
  math(EXPR w "0x${w}")
  math(EXPR h "0x${h}")
  if(NOT sig STREQUAL "89504e470d0a1a0a" OR size LESS 40000 OR w LESS 600 OR h LESS 600)
    message(FATAL_ERROR "${file}: not a plausible plot (signature ${sig}, ${size} bytes, ${w} x ${h} px)")
  endif()
  message(STATUS "${file}: PNG ${w} x ${h} px, ${size} bytes")
endfunction()

function(expect text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "missing ${what} (/${regex}/) in:\n${text}")
  endif()
endfunction()

# FES run folder: every marker of the mission, the title with the run kind and the verdict.
execute_process(COMMAND ${PY} ${SCRIPTS}/plot_timeseries.py --run ${fes_dir} --list-markers
                RESULT_VARIABLE rc OUTPUT_VARIABLE markers ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot_timeseries.py exited ${rc}:\n${err}")
endif()
check_png(${fes_dir}/timeseries.png)
expect("${markers}" "title\t[^\n]*fig9c_retarget_engine_fault  \\|  FES  \\|  PASS" "FES title")
expect("${markers}" "\n25\\.000\tretarget\tretarget to pad 'retarget'" "retarget at 25 s")
expect("${markers}" "\n33\\.000\tfault\tengine fault: thrust \\[300, 700\\] N, vanes ±10 deg" "fault at 33 s")
expect("${markers}" "\treplan\tplan [0-9]+ applied: retarget" "retarget replan")
expect("${markers}" "\treplan\tplan [0-9]+ applied: propulsion_fault" "propulsion-fault replan")
expect("${markers}" "\ttouchdown\ttouchdown on 'retarget'" "touchdown")
execute_process(COMMAND ${PY} ${SCRIPTS}/plot_trajectory.py ${fes_dir}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot_trajectory.py exited ${rc}:\n${err}")
endif()
check_png(${fes_dir}/trajectory.png)

# The same files laid out as an SVF run folder (scripts/svf), with an SVF summary without a verdict.
set(svf_dir ${OUT}/svf)
file(MAKE_DIRECTORY ${svf_dir}/vehicle_sim ${svf_dir}/flight_sw)
file(COPY ${fes_dir}/log.csv ${fes_dir}/config.resolved.yaml DESTINATION ${svf_dir}/vehicle_sim)
file(COPY ${fes_dir}/flight_log.csv ${fes_dir}/events.csv ${fes_dir}/plans.json DESTINATION ${svf_dir}/flight_sw)
file(WRITE ${svf_dir}/summary.json
     "{\"mission\": \"fig9c_retarget_engine_fault\", \"mode\": \"realtime\", \"valid\": true, \"pass\": null}\n")
execute_process(COMMAND ${PY} ${SCRIPTS}/plot_timeseries.py --run ${svf_dir} --list-markers
                RESULT_VARIABLE rc OUTPUT_VARIABLE markers ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot_timeseries.py (SVF layout) exited ${rc}:\n${err}")
endif()
check_png(${svf_dir}/timeseries.png)
expect("${markers}" "title\t[^\n]*  \\|  SVF real time  \\|  no verdict" "SVF title")
expect("${markers}" "\n33\\.000\tfault\t" "fault at 33 s (SVF layout)")
execute_process(COMMAND ${PY} ${SCRIPTS}/plot_trajectory.py --log ${svf_dir}/vehicle_sim/log.csv
                        --plans ${svf_dir}/flight_sw/plans.json --out ${svf_dir}/trajectory.png OUTPUT_QUIET
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot_trajectory.py (SVF layout) exited ${rc}:\n${err}")
endif()
check_png(${svf_dir}/trajectory.png)
