#pragma once
// Flight-software parameters: the `flight_sw:` section of a mission file (plus the mission header's
// `gnc_rate_hz` and `pads:` it refers to, common/params/mission_header.hpp). Strict: unknown keys rejected, errors "file:line:col: key:
// reason" (fsvf::ConfigError). The `control:` sub-section is parsed by control::ParseControlParams.
// Example and key reference: docs/flight_sw.md.
#include <string>
#include <vector>

#include "common/config/config_node.hpp"
#include "common/math/types.hpp"
#include "common/params/mission_header.hpp"
#include "common/time/time.hpp"
#include "flight_sw/control/control_params.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

namespace fsvf::fsw {

/// A named pad from the mission header's `pads:` list (inertial UEN, origin at the takeoff pad).
using fsvf::Pad;

/// "Fly to `pad_index` from mission time t_ns on."
struct RetargetCommand {
  TimeNs t_ns = 0;
  int pad_index = 0;
};

struct TargetParams {
  std::vector<Pad> pads;
  int takeoff_pad = 0;          ///< index into pads
  bool has_ascent = false;      ///< false: the first plan goes straight to the landing pad
  Vec3 ascent_r_I_m = Vec3::Zero();
  Vec3 ascent_v_I_mps = Vec3::Zero();
  int landing_pad = 0;
  std::vector<int> abort_pads;  ///< candidates for an emergency landing (closest one is chosen)
  std::vector<RetargetCommand> retargets;  ///< increasing t_ns
};

struct ReplanParams {
  double planning_lead_s = 0.5;         ///< t_apply = now + lead (solver time budget)
  double tracking_error_r_m = 3.0;      ///< replan (same target) when |r - r_ref| exceeds this
  double tracking_error_v_mps = 2.0;    ///< ... or |v - v_ref|
  double min_interval_s = 2.0;          ///< no tracking-error replan within this of the last plan
  double min_remaining_s = 3.0;         ///< no tracking/fault replan when the plan ends sooner
  double thrust_change_fraction = 0.02; ///< propulsion fault: relative change of an engine limit
  double late_plan_max_s = 1.0;         ///< a plan arriving later than t_apply + this is discarded
  int first_plan_retries = 3;           ///< failed first plans re-requested during warm-up
};

struct GuidanceParams {
  guidance::SolverOptions solver;
  double lambda1 = 1e-4;                ///< eq. 19 weight of |Tdot|^2 [s^2/N]
  double lambda2 = 10.0;                ///< eq. 19 weight of eta^2
  double glide_slope_rad = 30.0 * kDegToRad;
  double v_max_mps = 25.0;
  double r_tol_m = 0.1;
  double v_tol_mps = 0.05;
  double tilt_max_rad = 25.0 * kDegToRad;
  double tf_min_s = 3.0;
  double tf_max_s = 120.0;
  double descent_final_altitude_m = 4.0;   ///< descent plan ends this high above the pad ...
  double descent_final_speed_mps = 0.5;    ///< ... descending at this speed (landing takes over)
  /// Fraction of the maximum thrust a descent plan keeps out of its bounds while the engine still
  /// has its full range (no propulsion fault seen): a late thrust loss can still be braked. Plans
  /// after a fault use the whole remaining range (one fault per flight). 0: off.
  double descent_thrust_reserve = 0.0;
  bool enable_glide_slope = true;          ///< in descent plans (never in ascent plans)
  bool enable_max_speed = true;
  bool enable_thrust_rate = true;
  bool enable_altitude_thrust = true;
};

struct TakeoffConfig {
  double climb_rate_mps = 3.0;
  double end_altitude_m = 4.5;
};

struct LandingConfig {
  double descent_rate_mps = 0.5;
  double start_altitude_m = 4.0;
  /// Emergency landing (from mode 2, no plan): descend at this rate while above start_altitude_m,
  /// then at descent_rate_mps (0.5 m/s from 100 m would take more than 3 minutes).
  double emergency_descent_rate_mps = 2.0;
  /// Retarget while landing guidance is active (docs/flight_sw.md, "Retargets"): accepted and flown
  /// as a divert (hover-taxi at divert_speed_mps, then the vertical landing) when the new pad is at
  /// most divert_max_distance_m away horizontally, the vehicle is higher than divert_min_height_m
  /// over it and the fuel covers the divert; otherwise rejected with an event and a reason.
  double divert_max_distance_m = 30.0;
  double divert_min_height_m = 1.0;
  double divert_speed_mps = 1.5;
};

/// Feasibility monitor (docs/flight_sw.md, "Declared infeasibility"): the engine ranges of the sensor
/// frame against the estimated weight, and the fuel left against the plan's needs.
struct MonitorParams {
  /// thrust_below_weight: T_max < (1 + hover_margin) m g (no authority left to hover and brake).
  double hover_margin = 0.05;
  /// min_thrust_above_weight: T_min > m g / (1 + descent_margin) (cannot stop climbing / descend).
  double descent_margin = 0.05;
  /// A condition must hold this long before it is declared (sensor noise on the mass).
  double confirm_s = 0.2;
  /// fuel_short: in flight, fuel left (mass estimate - dry mass) < fuel_reserve_factor x the fuel of
  /// a vertical landing from the current height (mvm::VerticalLandingFuel_kg: at hover thrust, at
  /// landing.emergency_descent_rate_mps down to landing.start_altitude_m, then descent_rate_mps).
  /// 1.5 = the 50 % margin the plans keep for their own vertical landing (target manager); > 1 also
  /// makes the reserve shrink faster than the fuel in a steady descent, so a flight that is above it
  /// stays above it. 0 disables the check.
  double fuel_reserve_factor = 1.5;
  /// cannot_brake: the soft speed is landing.descent_rate_mps + this (the touchdown tolerance).
  double cannot_brake_speed_tol_mps = 0.1;
  /// cannot_brake is urgent (each 0.1 s at 10 m/s is a metre): its own, shorter confirmation.
  double cannot_brake_confirm_s = 0.03;
  /// cannot_brake is judged during this long after a thrust loss is first reported (the question is
  /// whether a soft landing exists from where the loss found the vehicle; later, the braking
  /// descent's own profile answers it).
  double cannot_brake_window_s = 0.25;
};

struct FlightSwParams {
  double gnc_rate_hz = 100.0;
  TimeNs period_ns = 10'000'000;
  TimeNs engine_start_time_ns = 0;       ///< mission time of the start command
  TimeNs startup_timeout_ns = 10 * kNsPerSecond;  ///< no flyable first plan by then -> idle
  TimeNs idle_time_ns = 5 * kNsPerSecond;         ///< idle -> shutdown
  bool has_shutdown_command = false;
  TimeNs shutdown_command_ns = 0;        ///< optional mission-time shutdown command
  TakeoffConfig takeoff;
  LandingConfig landing;
  TargetParams targets;
  ReplanParams replan;
  MonitorParams monitor;
  GuidanceParams guidance;
  control::ControlParams control;
  bool inject_solver_failure = false;    ///< test missions: from this time on every solve "fails"
  TimeNs inject_solver_failure_ns = 0;
};

/// Reads `flight_sw:` (calls Finish on it and its children). `pads` and the rate from the mission
/// header. Throws ConfigError.
[[nodiscard]] FlightSwParams ParseFlightSwParams(ConfigNode& flight_sw, std::vector<Pad> pads,
                                                 double gnc_rate_hz);

/// The `flight_sw:` section of a mission root whose header is already parsed. Does not Finish the
/// root (other sections belong to the simulator and the facility).
[[nodiscard]] FlightSwParams ParseMissionFlightSw(ConfigNode& mission_root, const MissionHeader& header);

/// Index of the pad called `name`, or -1.
[[nodiscard]] int FindPad(const std::vector<Pad>& pads, const std::string& name);

}  // namespace fsvf::fsw
