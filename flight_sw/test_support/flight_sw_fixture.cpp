#include "flight_sw/test_support/flight_sw_fixture.hpp"

#include "flight_sw/test_support/dtv_sim_fixture.hpp"

namespace fsvf::fsw::test {

VehicleParams DtvVehicle() {
  VehicleParams v = control::testsim::DtvParams();  // the one DTV design model of the flight_sw tests
  v.name = "dtv_single";
  v.engine.engine_count = 1;
  v.engine.startup_time_s = 3.0;  // the mode and executive tests fly the engine start-up
  return v;
}

FlightSwParams ThreePadParams() {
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

KinematicVehicleParams KinematicParamsOf(const VehicleParams& vehicle, TimeNs period_ns) {
  KinematicVehicleParams k;
  k.period_ns = period_ns;
  k.startup_ns = SecondsToNs(vehicle.engine.startup_time_s);
  k.mass_kg = vehicle.mass.mass_wet_kg;
  k.running = {vehicle.engine.thrust_min_N, vehicle.engine.thrust_max_N,
               vehicle.vanes.deflection_max_rad};
  return k;
}

KinematicVehicle::KinematicVehicle(const KinematicVehicleParams& params) : params_(params) {
  f_.mass_kg = params.mass_kg;
  f_.on_ground = 1;
  f_.engine_state = msg::EngineState::kOff;
}

void KinematicVehicle::Advance(const msg::ActuatorCommand& cmd, const FlightLogRow& log) {
  if (cmd.engine == msg::EngineRequest::kStart && f_.engine_state == msg::EngineState::kOff) {
    f_.engine_state = msg::EngineState::kStarting;
    start_request_ns_ = f_.t_ns;
  }
  // Running from the frame startup_ns after the request (this frame is the last one before it).
  if (f_.engine_state == msg::EngineState::kStarting &&
      f_.t_ns - start_request_ns_ >= params_.startup_ns - params_.period_ns) {
    f_.engine_state = msg::EngineState::kRunning;
    f_.thrust_min_N = params_.running.thrust_min_N;
    f_.thrust_max_N = params_.running.thrust_max_N;
    f_.vane_max_rad = params_.running.vane_max_rad;
  }
  if (cmd.engine == msg::EngineRequest::kShutdown) f_.engine_state = msg::EngineState::kOff;
  if (log.mode >= 1 && log.mode <= 3) {
    Vec3 r_I_m = log.r_ref_I_m + log.v_ref_I_mps * NsToSeconds(params_.period_ns);
    Vec3 v_I_mps = log.v_ref_I_mps;
    if (r_I_m.x() <= 0.0) {
      r_I_m.x() = 0.0;
      v_I_mps.setZero();
      f_.on_ground = 1;
      f_.touchdown = 1;
      if (touchdown_ns_ < 0) touchdown_ns_ = f_.t_ns;
    } else {
      f_.on_ground = 0;
    }
    for (int i = 0; i < 3; ++i) {
      f_.r_I_m[i] = r_I_m[i];
      f_.v_I_mps[i] = v_I_mps[i];
    }
  }
  f_.t_ns += params_.period_ns;
  ++f_.step;
}

}  // namespace fsvf::fsw::test
