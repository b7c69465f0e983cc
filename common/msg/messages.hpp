#pragma once
// Messages exchanged between vehicle_sim and flight_sw, defined once for both processes and the FES.
//
// Rules: trivially copyable, fixed-width fields, t_ns first, units and frames in names. Only link/
// serialises them (field by field, little-endian, doubles bit-exact); the in-process FES passes them
// by value. Changing a layout means bumping its kVersion; the link handshake compares a schema hash.
#include <cstdint>
#include <type_traits>

#include "common/time/time.hpp"

namespace fsvf::msg {

enum class MsgId : std::uint8_t {
  kSensorFrame = 1,
  kActuatorCommand = 2,
  kHandshake = 3,
};

/// Engine state as reported by the engine controller.
enum class EngineState : std::uint8_t {
  kOff = 0,       ///< not running, no thrust
  kStarting = 1,  ///< start sequence (spool-up to idle), thrust not yet controllable
  kRunning = 2,   ///< thrust follows the command within [thrust_min_N, thrust_max_N]
  kFailed = 3,    ///< flame-out or start failure
};

/// Navigation solution and engine status, vehicle_sim -> flight_sw, once per G&C period.
/// The sensor model stands in for navigation (the reference does not address it).
struct SensorFrame {
  static constexpr MsgId kId = MsgId::kSensorFrame;
  static constexpr std::uint8_t kVersion = 1;

  TimeNs t_ns = 0;             ///< sim time of the measurement
  double r_I_m[3] = {};        ///< position, inertial Up-East-North, origin at the takeoff pad
  double v_I_mps[3] = {};      ///< velocity in I
  double q_BI[4] = {1, 0, 0, 0};  ///< attitude body->inertial, scalar first
  double w_B_radps[3] = {};    ///< body angular rate in B
  double mass_kg = 0;          ///< mass estimate (fuel gauge)
  double thrust_N = 0;         ///< measured engine thrust
  double thrust_min_N = 0;     ///< currently available thrust range (changes on a fault)
  double thrust_max_N = 0;
  double vane_max_rad = 0;     ///< currently available vane deflection limit (symmetric)
  EngineState engine_state = EngineState::kOff;
  std::uint8_t on_ground = 0;  ///< 1 while resting on a pad/ground (weight on legs)
  std::uint8_t touchdown = 0;  ///< 1 from the touchdown event on
  std::uint8_t end_of_run = 0; ///< 1: the simulator ends the run (the flight software closes its logs)
  std::uint32_t step = 0;      ///< G&C step index k (lockstep bookkeeping)
};

/// Engine request from the flight software.
enum class EngineRequest : std::uint8_t {
  kNone = 0,      ///< keep the current state
  kStart = 1,     ///< start the engine (warm-up to idle)
  kShutdown = 2,  ///< cut fuel
};

/// Actuator commands, flight_sw -> vehicle_sim, once per G&C period; held until the next one.
struct ActuatorCommand {
  static constexpr MsgId kId = MsgId::kActuatorCommand;
  static constexpr std::uint8_t kVersion = 1;

  TimeNs t_ns = 0;               ///< time of the sensor frame this command answers
  double thrust_cmd_N = 0;       ///< engine thrust command (before vane losses)
  double vane_pitch_rad = 0;     ///< vane pair 1: jet deflection about body y
  double vane_yaw_rad = 0;       ///< vane pair 2: jet deflection about body z
  double vane_roll_rad = 0;      ///< differential deflection of both pairs: roll about body x
  EngineRequest engine = EngineRequest::kNone;
  std::int8_t mode = -1;         ///< flight mode (-1..4), for logs and the simulator's bookkeeping
  std::uint8_t reserved[2] = {};
  std::uint32_t step = 0;        ///< echoes SensorFrame::step
};

/// Link handshake: sent by both sides until the peer's is received; run refused on mismatch.
struct Handshake {
  static constexpr MsgId kId = MsgId::kHandshake;
  static constexpr std::uint8_t kVersion = 2;

  TimeNs t_ns = 0;
  std::uint32_t schema_hash = 0;          ///< hash of every message layout (link/schema)
  std::uint32_t sensor_frame_hash = 0;    ///< per-message hashes say which one differs
  std::uint32_t actuator_command_hash = 0;
  std::uint8_t role = 0;                  ///< 1 vehicle_sim, 2 flight_sw
  std::uint8_t mode = 0;                  ///< 1 lockstep, 2 realtime
  std::uint8_t reserved[2] = {};
  std::uint32_t period_ns = 0;            ///< G&C period both sides must agree on
  std::uint32_t session_id = 0;           ///< sender's random id of this run (never 0 once drawn)
};

/// The names of the codes in logs and reports (log.csv engine_state, flight_log.csv engine_request).
[[nodiscard]] constexpr const char* EngineStateName(EngineState s) {
  switch (s) {
    case EngineState::kOff: return "off";
    case EngineState::kStarting: return "starting";
    case EngineState::kRunning: return "running";
    case EngineState::kFailed: return "failed";
  }
  return "?";
}
[[nodiscard]] constexpr const char* EngineRequestName(EngineRequest r) {
  switch (r) {
    case EngineRequest::kNone: return "none";
    case EngineRequest::kStart: return "start";
    case EngineRequest::kShutdown: return "shutdown";
  }
  return "?";
}

static_assert(std::is_trivially_copyable_v<SensorFrame>);
static_assert(std::is_trivially_copyable_v<ActuatorCommand>);
static_assert(std::is_trivially_copyable_v<Handshake>);

}  // namespace fsvf::msg
