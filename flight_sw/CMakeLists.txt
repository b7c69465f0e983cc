# Flight software: one library per folder (see docs/flight_sw.md). Order = dependency order.
add_subdirectory(gnc_types)
add_subdirectory(guidance/optimal)
add_subdirectory(guidance/planner)
# Control engineer: control (fsvf_control) and guidance/takeoff_landing (fsvf_takeoff_landing) go
# here, before the MVM folders below, which link them.
add_subdirectory(control)
add_subdirectory(guidance/takeoff_landing)

# MVM / executive (keep last: they compose the libraries above).
add_subdirectory(config)
add_subdirectory(mvm)
add_subdirectory(core)
add_subdirectory(executive)
# Test fixtures (alloc counter, truth model, kinematic vehicle) of the tests above.
add_subdirectory(test_support)
