#pragma once
// Open-loop command source for vehicle_sim runs without flight software (mission `open_loop:`).
#include "common/msg/messages.hpp"
#include "common/time/time.hpp"
#include "vehicle_sim/sim_mission.hpp"

namespace fsvf::vsim {

/// Command at time t: engine start request from engine_start_s (until the engine leaves kOff),
/// shutdown from shutdown_s, thrust and vanes linearly interpolated in the profile (held at the ends).
[[nodiscard]] msg::ActuatorCommand OpenLoopCommand(const OpenLoopParams& p, TimeNs t_ns,
                                                   msg::EngineState engine_state);

}  // namespace fsvf::vsim
