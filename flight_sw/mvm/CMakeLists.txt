# Mission and vehicle management: flight mode selector, target manager.
# The transition table (mode_selector) and its guards and actions (mode_manager).
fsvf_add_library(fsvf_mode_selector
  SOURCES mode_selector.cpp mode_manager.cpp
  DEPS fsvf_common)

fsvf_add_library(fsvf_mvm
  SOURCES target_manager.cpp feasibility_monitor.cpp
  DEPS fsvf_mode_selector fsvf_fsw_config fsvf_gnc_types fsvf_params fsvf_optimal_guidance)

fsvf_add_test(mode_selector_test
  SOURCES mode_selector_test.cpp mode_manager_test.cpp
  DEPS fsvf_mode_selector)

fsvf_add_test(target_manager_test
  SOURCES target_manager_test.cpp feasibility_monitor_test.cpp
  DEPS fsvf_mvm fsvf_fsw_fixture)
