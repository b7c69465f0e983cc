# Campaigns: plan (campaign file -> scenarios), run (worker processes flying the FES in memory),
# merge (runs.csv, solves.csv, summary.json with statistics and coverage, junit.xml). docs/campaign.md.
fsvf_add_library(fsvf_campaign
  SOURCES campaign_spec.cpp plan.cpp csv.cpp stats.cpp result.cpp runner.cpp merge.cpp diff.cpp
  DEPS fsvf_fes fsvf_mission_file fsvf_mode_selector fsvf_common fmt::fmt nlohmann_json::nlohmann_json yaml-cpp::yaml-cpp)

fsvf_add_executable(campaign
  SOURCES campaign_main.cpp
  DEPS fsvf_campaign)

fsvf_add_test(campaign_test
  SOURCES campaign_test.cpp
  DEPS fsvf_campaign
  LABELS campaign)

# End to end through the executable (~15-25 s on 2 cores): errored rows, --resume, rerun.
add_test(NAME campaign:cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_cli_test.sh ${CMAKE_BINARY_DIR}/bin
         ${CMAKE_BINARY_DIR}/test_work WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(campaign:cli PROPERTIES LABELS campaign)

# Six rows as the two-process SVF in lockstep beside the FES (~15 s): same verdicts and digests.
add_test(NAME campaign:svf_lockstep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_svf_test.sh ${CMAKE_BINARY_DIR}/bin
         ${CMAKE_BINARY_DIR}/test_work WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(campaign:svf_lockstep PROPERTIES LABELS campaign TIMEOUT 300)
