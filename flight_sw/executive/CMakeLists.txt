# Real-time executive: periodic G&C task, solver worker, logger; mailboxes, ring buffer, histograms.
fsvf_add_library(fsvf_executive
  SOURCES executive.cpp
  DEPS fsvf_flight_log fsvf_planner Threads::Threads)

# Adapters of the real core (FlightSoftware) and plan solver (guidance::WarmStartSolver).
fsvf_add_library(fsvf_executive_fsw
  SOURCES fsw_adapters.cpp
  DEPS fsvf_executive fsvf_flight_software fsvf_planner)

# fsvf_alloc_counter replaces malloc & co. and operator new of the test executables (allocation count).
fsvf_add_test(executive_test
  SOURCES
    mailbox_test.cpp
    ring_buffer_test.cpp
    executive_test.cpp
  DEPS fsvf_executive fsvf_alloc_counter)

fsvf_add_test(executive_fsw_test
  SOURCES executive_fsw_test.cpp
  DEPS fsvf_executive_fsw fsvf_alloc_counter fsvf_fsw_fixture)

# Timing of the flight software + Ipopt on a kinematic vehicle (JSON to stdout).
fsvf_add_executable(fsw_bench
  SOURCES fsw_bench.cpp
  DEPS fsvf_executive_fsw fsvf_fsw_fixture fsvf_params nlohmann_json::nlohmann_json)
