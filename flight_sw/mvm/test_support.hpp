#pragma once
// Test fixtures shared by the MVM, core and executive tests: the DTV design model (control's test
// model plus the engine start-up) and a small three-pad mission.
#include "common/params/vehicle_params.hpp"
#include "flight_sw/control/control_test_sim.hpp"
#include "flight_sw/config/flight_sw_params.hpp"

namespace fsvf::fsw::test {

inline VehicleParams DtvVehicle() {
  VehicleParams v = control::testsim::DtvParams();  // the one DTV design model of the flight_sw tests
  v.name = "dtv_single";
  v.engine.engine_count = 1;
  v.engine.startup_time_s = 3.0;  // the mode and executive tests fly the engine start-up
  return v;
}

/// Pads: 0 takeoff [0,0,0], 1 landing [0,-100,50], 2 abort_west [0,-40,-40], 3 abort_east [0,30,0].
/// Ascent to [100,-50,25]; abort pads 0, 2, 3; no retargets (tests add them).
inline FlightSwParams ThreePadParams() {
  FlightSwParams p;
  p.targets.pads = {{"takeoff", Vec3(0, 0, 0)},
                    {"landing", Vec3(0, -100, 50)},
                    {"abort_west", Vec3(0, -40, -40)},
                    {"abort_east", Vec3(0, 30, 0)}};
  p.targets.takeoff_pad = 0;
  p.targets.landing_pad = 1;
  p.targets.has_ascent = true;
  p.targets.ascent_r_I_m = Vec3(100, -50, 25);
  p.targets.abort_pads = {0, 2, 3};
  p.engine_start_time_ns = kNsPerSecond;
  p.control.period_s = 0.01;
  return p;
}

}  // namespace fsvf::fsw::test
