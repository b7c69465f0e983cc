#pragma once
// Target manager: the mission's target list and the replanning policy (reference, target manager).
//
// It decides when a new plan is needed and builds the guidance::OptimalProblem for it:
//   - first plan (during engine warm-up) from the state at the end of takeoff guidance,
//   - phase change (ascent target reached -> descent to the landing pad),
//   - tracking error beyond a threshold (same target),
//   - propulsion fault (the engine limits of the sensor frame differ from those of the plan),
//   - retarget command at a mission time (new landing pad).
// Every plan starts from the state predicted at t_apply = now + planning lead, along the current plan
// with the current deviation carried forward. Pure core: no clocks, no threads, no allocation in
// Update().
#include <cstdint>
#include <optional>

#include "common/math/types.hpp"
#include "common/params/vehicle_params.hpp"
#include "common/time/time.hpp"
#include "flight_sw/config/flight_sw_params.hpp"
#include "flight_sw/gnc_types/gnc_types.hpp"
#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

namespace fsvf::mvm {

enum class Phase : std::uint8_t { kAscent, kDescent };

enum class ReplanReason : std::uint8_t {
  kFirstPlan,
  kPhaseChange,
  kTrackingError,
  kPropulsionFault,
  kRetarget,
  kRetry,
};
[[nodiscard]] const char* ReasonName(ReplanReason r);
[[nodiscard]] const char* PhaseName(Phase p);

/// What the flight software should ask the solver for.
struct PlanSpec {
  ReplanReason reason = ReplanReason::kFirstPlan;
  Phase phase = Phase::kAscent;
  TimeNs t_apply_ns = 0;
  gnc::EngineLimits limits;   ///< engine ranges the problem was built with
  guidance::OptimalProblem problem;
};

/// A descent plan ending closer than this to the pad (horizontally) reaches it, whatever its kind.
inline constexpr double kPadReachedTol_m = 0.1;
/// Landing guidance diverts (hover-taxi, then descends) while the pad is farther than this ...
inline constexpr double kDivertStart_m = 2.0;
/// ... and until it is closer than this.
inline constexpr double kDivertDone_m = 0.5;

/// What an applied plan says of the pad (logged as a pad_status event).
enum class PadStatus : std::uint8_t { kNotDescent, kReached, kUnreachable };

/// A retarget command that came while landing guidance was active: accepted (divert) or rejected.
struct RetargetDecision {
  bool accepted = false;
  const char* reason = "";  ///< static: divert, emergency_landing, declared_infeasible, too_low, too_far, fuel
  int pad = -1;             ///< the commanded pad
  double distance_m = 0;    ///< horizontal distance to it
};

/// Inputs of one G&C period in optimal guidance.
struct TargetManagerInput {
  TimeNs t_ns = 0;
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  double mass_kg = 0;
  gnc::EngineLimits limits;
  bool request_outstanding = false;        ///< a plan was requested and is not resolved yet
  const guidance::Trajectory* plan = nullptr;  ///< the plan being flown
  TimeNs plan_t0_ns = 0;                   ///< its start time (t_s = 0)
};

/// Horizontal range of a descent plan at the speed limit: v_max x tf_max x kRangeSpeedFactor. The
/// speed limit is soft in the NLP (eq. 26-27, |v| <= v_max + eta): beyond this range a plan still
/// "reaches" the pad, at several times v_max and climbing hundreds of metres for the glide cone, and no
/// controller tuned for v_max can fly it (seen: a pad 1500 m away, plans at 30 m/s, a climb to 500 m).
inline constexpr double kRangeSpeedFactor = 1.5;
/// A descent plan's thrust reserve is kept only if it leaves the plan at least this fraction of its
/// weight to brake with (derated thrust >= 1.1 m g: 1 m/s^2).
inline constexpr double kReserveMinBrake = 0.1;
/// True when the problem's target lies beyond that range (horizontal distance start -> target).
[[nodiscard]] bool BeyondRange(const guidance::OptimalProblem& p);

class TargetManager {
 public:
  TargetManager(const VehicleParams& design_model, const fsw::FlightSwParams& params);

  /// The first plan, requested at the engine start: from the end of takeoff guidance over the pad.
  [[nodiscard]] PlanSpec FirstPlan(TimeNs now_ns, double mass_kg, const gnc::EngineLimits& limits);
  /// One period of optimal guidance: a plan request, or nothing. Never allocates.
  [[nodiscard]] std::optional<PlanSpec> Update(const TargetManagerInput& in);

  /// The flight software applied the plan it asked for with `spec` (at t0_ns). A min-error descent
  /// plan that misses the pad by kPadReachedTol_m or more marks it unreachable (never a reached one).
  PadStatus OnPlanApplied(const PlanSpec& spec, const guidance::SolveResult& result, TimeNs t0_ns);

  /// Landing guidance (mode 3): consumes the retarget commands due at t and decides each (policy in
  /// docs/flight_sw.md, "Retargets"); returns the decision of the last one due, if any.
  [[nodiscard]] std::optional<RetargetDecision> UpdateLanding(TimeNs t_ns, const Vec3& r_I_m,
                                                              double mass_kg);
  /// Landing guidance begins: divert first if the pad is more than kDivertStart_m away (a retarget
  /// replan that came too late for optimal guidance).
  void BeginLanding(const Vec3& r_I_m);
  /// True when the divert ended on this call (the pad is within kDivertDone_m).
  bool UpdateDivert(const Vec3& r_I_m);
  [[nodiscard]] bool Diverting() const { return diverting_; }

  /// Declared infeasible: no more plans, landing guidance lands where the vehicle is.
  void DeclareInfeasible();
  [[nodiscard]] bool Declared() const { return declared_; }
  /// A min-error descent is being flown (fuel committed): no tracking-error replans.
  [[nodiscard]] bool CommittedMinError() const { return committed_min_error_; }

  /// The plan asked for with `spec` was not flown (late, discarded): re-arm its trigger.
  void OnPlanRejected(const PlanSpec& spec);

  /// Emergency: land at the closest abort pad (horizontal distance); returns its index.
  int BeginEmergency(const Vec3& r_I_m);
  [[nodiscard]] int ClosestAbortPad(const Vec3& r_I_m) const;

  [[nodiscard]] Phase CurrentPhase() const { return phase_; }
  [[nodiscard]] int LandingPadIndex() const { return landing_pad_; }
  [[nodiscard]] const Vec3& LandingPad_I_m() const;
  [[nodiscard]] const Vec3& TakeoffPad_I_m() const;
  /// False once a plan came back as minimum landing error (fuel cannot reach the pad).
  [[nodiscard]] bool PadReachable() const { return pad_reachable_; }
  [[nodiscard]] bool Emergency() const { return emergency_; }
  [[nodiscard]] int RetargetsApplied() const { return next_retarget_; }

  /// The problem for a plan of `phase` from the given initial state (exposed for tests and the FES).
  [[nodiscard]] guidance::OptimalProblem BuildProblem(Phase phase, const Vec3& r0_I_m,
                                                      const Vec3& v0_I_mps, const Vec3& thrust0_I_N,
                                                      double mass_kg,
                                                      const gnc::EngineLimits& limits) const;

  /// The state predicted at t_apply: along the plan, plus the deviation (e_r + e_v * dt, e_v).
  struct Predicted {
    Vec3 r_I_m, v_I_mps, thrust_I_N;
    double mass_kg = 0;
  };
  [[nodiscard]] static Predicted Predict(const guidance::Trajectory& plan, TimeNs plan_t0_ns,
                                         TimeNs now_ns, TimeNs t_apply_ns, const Vec3& r_I_m,
                                         const Vec3& v_I_mps, double mass_kg);

 private:
  [[nodiscard]] bool LimitsChanged(const gnc::EngineLimits& a, const gnc::EngineLimits& b) const;
  [[nodiscard]] gnc::EngineLimits Effective(const gnc::EngineLimits& l) const;
  /// The thrust reserve of a plan: guidance.descent_thrust_reserve x T_max for a descent while the
  /// engine limits are the design model's (no fault seen), else 0; and 0 when the reserved plan would
  /// keep less than (1 + kReserveMinBrake) x its weight of derated thrust (all or nothing).
  [[nodiscard]] double DescentThrustReserve_N(Phase phase, const gnc::EngineLimits& effective,
                                              double mass_kg) const;
  PlanSpec Make(ReplanReason reason, Phase phase, TimeNs t_apply_ns, const TargetManagerInput& in);

  VehicleParams vehicle_;
  fsw::FlightSwParams params_;
  Phase phase_ = Phase::kAscent;
  int landing_pad_ = 0;
  int next_retarget_ = 0;
  bool pad_reachable_ = true;
  bool emergency_ = false;
  bool retarget_replan_pending_ = false;
  bool descent_request_out_ = false;  // a descent plan was asked for (Make) and is not applied/rejected yet
  bool diverting_ = false;
  bool declared_ = false;
  bool committed_min_error_ = false;
  gnc::EngineLimits plan_limits_{};   // limits the flown plan was computed with
  TimeNs plan_applied_ns_ = 0;
  TimeNs plan_end_ns_ = 0;
  bool have_plan_ = false;
};

}  // namespace fsvf::mvm
