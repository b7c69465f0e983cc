# Cross-module tests (closed-loop missions, check cases, equivalence, soak, fuzz).
#
# Closed-loop missions: one ctest test per mission file. `fes` exits 0 iff the run's verdict is pass
# (the mission file states its expected outcome and pass criteria), 1 on fail, 2 on bad input.
# Label `mission`: ctest -L mission. Run folders land in the build tree (out/missions/NAME).
set(FSVF_MISSIONS
  1d_nominal
  fig9a_nominal_3d
  fig9b_retarget
  fig9c_retarget_engine_fault
  fig9d_wind_gust
  fuel_short
  solver_failure
  no_trajectory)

foreach(mission IN LISTS FSVF_MISSIONS)
  set(file ${CMAKE_SOURCE_DIR}/config/missions/${mission}.yaml)
  if(EXISTS ${file})
    add_test(NAME mission:${mission}
             COMMAND $<TARGET_FILE:fes> --mission ${file}
                     --out ${CMAKE_BINARY_DIR}/out/missions/${mission} --no-plot)
    set_tests_properties(mission:${mission} PROPERTIES LABELS mission TIMEOUT 120)
  endif()
endforeach()

# Determinism: the same mission twice gives the same command digest (summary.json).
add_test(NAME mission:determinism_fig9d
         COMMAND ${CMAKE_COMMAND}
                 -DFES=$<TARGET_FILE:fes>
                 -DMISSION=${CMAKE_SOURCE_DIR}/config/missions/fig9d_wind_gust.yaml
                 -DOUT=${CMAKE_BINARY_DIR}/out/determinism
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)
set_tests_properties(mission:determinism_fig9d PROPERTIES LABELS mission TIMEOUT 240)
include(${CMAKE_CURRENT_SOURCE_DIR}/plots.cmake)   # timeseries.png and trajectory.png of a run folder

# Rerun: fes --mission RUN/config.resolved.yaml flies the run again bit for bit (overrides included).
include(${CMAKE_CURRENT_SOURCE_DIR}/rerun.cmake)

# The run record end to end: null facts, provenance, --mat, svf_verdict's join (valid, invalid, malformed).
add_test(NAME mission:run_record_null_facts_and_join
         COMMAND ${CMAKE_COMMAND} -DFES=$<TARGET_FILE:fes> -DSVF_VERDICT=$<TARGET_FILE:svf_verdict>
                 -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/out/run_record
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_record.cmake)
set_tests_properties(mission:run_record_null_facts_and_join PROPERTIES LABELS mission TIMEOUT 120)
