# vehicle_sim: 6-DoF vehicle/environment/sensor simulator (CVODE). See docs/vehicle_sim.md.
fsvf_add_library(fsvf_vehicle_sim
  SOURCES
    sim_mission.cpp
    environment.cpp
    vehicle_model.cpp
    vehicle_simulator.cpp
    sim_log.cpp
    open_loop.cpp
    sim_run_outputs.cpp
    braking_bound.cpp
  DEPS fsvf_params fsvf_common fsvf_run_record SUNDIALS::cvode SUNDIALS::nvecserial fmt::fmt
       nlohmann_json::nlohmann_json yaml-cpp::yaml-cpp)

fsvf_add_executable(vehicle_sim
  SOURCES app/main.cpp app/svf_loop.cpp
  DEPS fsvf_vehicle_sim fsvf_link fsvf_mat nlohmann_json::nlohmann_json)

fsvf_add_executable(vehicle_sim_bench
  SOURCES bench/main.cpp
  DEPS fsvf_vehicle_sim nlohmann_json::nlohmann_json)

fsvf_add_test(vehicle_sim_test
  SOURCES check_cases_test.cpp simulator_test.cpp config_errors_test.cpp dispersions_test.cpp
  DEPS fsvf_vehicle_sim)

fsvf_add_test(braking_bound_test
  SOURCES braking_bound_test.cpp
  DEPS fsvf_vehicle_sim)

# The executable rejects a malformed mission with exit code 2 and the file:line:col message.
add_test(NAME vehicle_sim_app:exits_2_on_malformed_mission
         COMMAND sh -c "$<TARGET_FILE:vehicle_sim> --mission vehicle_sim/test_data/m_bad_fault_type.yaml --out \"$0\" 2>\"$0.err\"; rc=$?; grep -q 'm_bad_fault_type.yaml:23:12: faults\\[1\\].type' \"$0.err\" && test $rc -eq 2"
                 ${CMAKE_CURRENT_BINARY_DIR}/app_exit2
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME vehicle_sim_app:open_loop_hop_writes_run_folder
         COMMAND sh -c "rm -rf \"$0\" && $<TARGET_FILE:vehicle_sim> --mission config/missions/open_loop_hop.yaml --out \"$0\" && test -s \"$0/log.csv\" && test -s \"$0/summary.json\" && grep -q git_revision \"$0/config.resolved.yaml\""
                 ${CMAKE_CURRENT_BINARY_DIR}/app_hop
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
