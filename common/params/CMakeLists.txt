# Parameter loaders (vehicle, mission): see docs/vehicle_sim.md
fsvf_add_library(fsvf_params
  SOURCES
    vehicle_loader.cpp
    mission_params.cpp
  DEPS fsvf_common)
