# Vehicle parameters and their loader; the mission header every reader shares (mission_header.hpp).
fsvf_add_library(fsvf_params
  SOURCES
    vehicle_loader.cpp
    mission_header.cpp
  DEPS fsvf_common)
