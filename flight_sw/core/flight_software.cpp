#include "flight_sw/core/flight_software.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/math/rotation.hpp"
#include "flight_sw/guidance/takeoff_landing/braking_descent.hpp"

namespace fsvf::fsw {
namespace {

guidance::TakeoffParams ToTakeoff(const TakeoffConfig& c) {
  guidance::TakeoffParams p;
  p.climb_rate_mps = c.climb_rate_mps;
  p.end_altitude_m = c.end_altitude_m;
  return p;
}

guidance::LandingParams ToLanding(const LandingConfig& c) {
  guidance::LandingParams p;
  p.descent_rate_mps = c.descent_rate_mps;
  p.start_altitude_m = c.start_altitude_m;
  return p;
}

mvm::ModeManagerParams ToModeManager(const FlightSwParams& p) {
  mvm::ModeManagerParams m;
  m.engine_start_time_ns = p.engine_start_time_ns;
  m.has_shutdown_command = p.has_shutdown_command;
  m.shutdown_command_ns = p.shutdown_command_ns;
  m.startup_timeout_ns = p.startup_timeout_ns;
  m.idle_time_ns = p.idle_time_ns;
  m.takeoff_end_altitude_m = p.takeoff.end_altitude_m;
  m.landing_start_altitude_m = p.landing.start_altitude_m;
  m.inject_solver_failure = p.inject_solver_failure;
  m.inject_solver_failure_ns = p.inject_solver_failure_ns;
  return m;
}

std::int8_t Code(mvm::Mode m) { return static_cast<std::int8_t>(mvm::ModeCode(m)); }

}  // namespace

FlightSoftware::FlightSoftware(const VehicleParams& design_model, const FlightSwParams& params)
    : vehicle_(design_model),
      params_(params),
      controller_(design_model, params.control),
      modes_(ToModeManager(params)),
      targets_(design_model, params),
      monitor_(design_model, params),
      takeoff_(ToTakeoff(params.takeoff)),
      landing_(ToLanding(params.landing)),
      first_plan_retries_left_(params.replan.first_plan_retries) {
  events_.reserve(kEventCapacity);
  // Reserve the plan storage once, so that swapping plans in never allocates in Step().
  const std::size_t n = static_cast<std::size_t>(std::max(params.guidance.solver.nodes, 2)) + 8;
  active_.result.trajectory.points.reserve(n);
  retired_.result.trajectory.points.reserve(n);
  result_.result.trajectory.points.reserve(n);
  log_.landing_pad = static_cast<std::int16_t>(targets_.LandingPadIndex());
}

msg::ActuatorCommand FlightSoftware::Step(const msg::SensorFrame& f) noexcept {
  const gnc::EngineLimits lim = ReadFrame(f);
  HandleDueResult(f.t_ns);  // a plan due now is switched in (or fails / is discarded)
  MonitorFeasibility(f);    // thrust range against the weight: declared once, in any mode
  CheckBrakingHandover(f);  // a thrust loss the descent plan cannot brake with: land now
  RunModeLogic(f);          // guards -> transitions -> actions
  if (modes_.Current() == mvm::Mode::kLanding) UpdateLanding(f.t_ns);  // retargets, divert

  const mvm::Mode mode = modes_.Current();
  const ModeGuidance g = Guide(mode, f, lim);
  msg::ActuatorCommand cmd;
  cmd.t_ns = f.t_ns;
  cmd.step = f.step;
  cmd.mode = Code(mode);
  cmd.thrust_cmd_N = g.thrust_cmd_N;
  cmd.engine = g.engine;
  control::ControlOutput out;
  if (g.controlled && !controlled_last_step_) {
    // Control starts (takeoff from the pad) or restarts (after an open-loop mode): the disturbance
    // estimate starts from zero; on the ground it waits for liftoff (the ground reaction is no
    // disturbance), in flight it estimates at once.
    controller_.ResetDisturbanceEstimate(/*airborne=*/f.on_ground == 0);
  }
  controlled_last_step_ = g.controlled;
  if (g.controlled) {
    out = controller_.Step(g.ref, nav_, lim, Vec3::Zero(), g.height_above_pad_m);
    cmd.thrust_cmd_N = out.thrust_cmd_N;
    cmd.vane_pitch_rad = out.vane_pitch_rad;
    cmd.vane_yaw_rad = out.vane_yaw_rad;
    cmd.vane_roll_rad = out.vane_roll_rad;
  }
  if (out.touchdown_gate_holding != gate_holding_) {
    // The touchdown gate (control) stopped or resumed the descent: an event with the height.
    gate_holding_ = out.touchdown_gate_holding;
    if (gate_holding_) ++counters_.touchdown_gate_holds;
    MvmEvent e = MakeMvmEvent(f.t_ns, MvmEventKind::kTouchdownGate, ModeCode(), ModeCode(),
                              gate_holding_ ? "hold" : "resume", "", LandingPad());
    e.value_m = nav_.r_I_m.x() - targets_.LandingPad_I_m().x();
    Event(e);
  }
  if (mode == mvm::Mode::kOptimal && active_.valid) Replan(f.t_ns);
  WriteLog(f, cmd, g, out);
  return cmd;
}

// Counters, navigation state and engine limits of this frame; returns the limits control uses (the
// design model's while the engine reports no range).
gnc::EngineLimits FlightSoftware::ReadFrame(const msg::SensorFrame& f) {
  if (counters_.steps > 0 && f.t_ns <= last_t_ns_) ++counters_.non_monotonic_frames;
  last_t_ns_ = f.t_ns;
  ++counters_.steps;
  log_.solver_event = SolverEvent::kNone;
  log_.solver_event_plan_id = 0;
  solver_failure_ = false;
  if (modes_.Current() != mvm::Mode::kOptimal) abort_to_pad_ = false;  // the emergency has begun

  nav_ = gnc::FromSensorFrame(f);
  limits_ = gnc::LimitsFromSensorFrame(f);
  if (nav_.mass_kg <= 0.0) nav_.mass_kg = vehicle_.mass.mass_wet_kg;
  gnc::EngineLimits lim = limits_;
  if (!(lim.thrust_max_N > lim.thrust_min_N && lim.thrust_max_N > 0.0)) {
    lim = {vehicle_.engine.thrust_min_N, vehicle_.engine.thrust_max_N,
           vehicle_.vanes.deflection_max_rad};
  }
  return lim;
}

mvm::GuardInputs FlightSoftware::GuardInputsOf(const msg::SensorFrame& f) const {
  mvm::GuardInputs in;
  in.t_ns = f.t_ns;
  in.engine_state = f.engine_state;
  in.on_ground = f.on_ground != 0;
  in.touchdown = f.touchdown != 0;
  in.r_up_m = nav_.r_I_m.x();
  in.takeoff_pad_up_m = targets_.TakeoffPad_I_m().x();
  in.landing_pad_up_m = targets_.LandingPad_I_m().x();
  in.first_plan_ready = first_plan_ready_;
  in.solver_failure = solver_failure_ || abort_to_pad_;
  in.descent_plan_active = active_.valid && active_.spec.phase == mvm::Phase::kDescent;
  if (in.descent_plan_active) {
    in.plan_end_ns = ActivePlanEnd_ns();
  }
  in.brake_now = brake_now_;
  in.infeasible_land = declared_ == mvm::Declared::kThrustBelowWeight ||
                       declared_ == mvm::Declared::kFuelShort ||
                       declared_ == mvm::Declared::kCannotBrake;
  in.infeasible_terminate = declared_ == mvm::Declared::kMinThrustAboveWeight;
  return in;
}

void FlightSoftware::RunModeLogic(const msg::SensorFrame& f) {
  const TimeNs t = f.t_ns;
  const mvm::PeriodStart start = modes_.BeginPeriod(GuardInputsOf(f));
  if (start.injected_failure) {
    solver_failure_ = true;
    Event(MakeMvmEvent(t, MvmEventKind::kPlanFailed, ModeCode(), ModeCode(), "injected_failure"));
    log_.solver_event = SolverEvent::kFailed;
  }
  if (start.first_engine_failure) {
    Event(MakeMvmEvent(t, MvmEventKind::kEngineFailure, ModeCode(), ModeCode(), "engine_failed"));
  }
  // Each guard sees the effect of the transitions before it: only an action changes the inputs, so
  // they are rebuilt after each one (not before every guard: the G&C step's cost).
  mvm::GuardInputs in = GuardInputsOf(f);
  for (const mvm::Signal s : mvm::kGuardOrder) {
    if (!modes_.Holds(s, in)) continue;
    const std::optional<mvm::ModeTransition> tr = modes_.Apply(s, t);
    if (!tr) continue;
    Event(MakeMvmEvent(t, MvmEventKind::kTransition, Code(tr->event.from), Code(tr->event.to),
                       mvm::SignalName(tr->event.signal), mvm::ActionName(tr->event.action),
                       LandingPad()));
    Perform(tr->effects, t);
    if (tr->event.action == mvm::Action::kBeginLanding) {
      if (brake_now_) {
        // Early hand-over: no plan can reach the landing box any more; the one being solved is moot.
        ++counters_.braking_handovers;
        outstanding_.active = false;
        outbox_.reset();
        have_result_ = false;
        MvmEvent e = MakeMvmEvent(t, MvmEventKind::kBraking, ModeCode(), ModeCode(), "handover",
                                  "landing_box_unreachable", LandingPad());
        e.value_m = brake_drop_m_;
        Event(e);
        brake_now_ = false;
        braking_descent_ = true;
      }
      targets_.BeginLanding(nav_.r_I_m);
      if (targets_.Diverting()) {
        ++counters_.diverts;
        Event(MakeMvmEvent(t, MvmEventKind::kRetarget, ModeCode(), ModeCode(), "divert",
                           "landing_begins_off_pad", LandingPad()));
      }
    }
    in = GuardInputsOf(f);
  }
}

void FlightSoftware::Perform(const mvm::ActionEffects& effects, TimeNs t_ns) {
  if (effects.request_first_plan) Issue(targets_.FirstPlan(t_ns, nav_.mass_kg, limits_), t_ns);
  if (effects.anchor_first_plan) {
    // The first plan starts where takeoff guidance hands over: now.
    active_.t0_ns = t_ns;
    LogPadStatus(targets_.OnPlanApplied(active_.spec, active_.result, t_ns), t_ns);
  }
  if (effects.safe_landing || effects.emergency_landing) {
    // No more plans: cancel the outstanding request; a late result will be discarded.
    outstanding_.active = false;
    outbox_.reset();
    have_result_ = false;
  }
  if (effects.emergency_landing) {
    const int pad = targets_.BeginEmergency(nav_.r_I_m);
    // No more plans: cancel the outstanding request; a late result will be discarded.
    outstanding_.active = false;
    outbox_.reset();
    have_result_ = false;
    Event(MakeMvmEvent(t_ns, MvmEventKind::kEmergency, ModeCode(), ModeCode(), "closest_abort_pad", "",
                       static_cast<std::int16_t>(pad)));
  }
}

FlightSoftware::ModeGuidance FlightSoftware::Guide(mvm::Mode mode, const msg::SensorFrame& f,
                                                   const gnc::EngineLimits& lim) const {
  using mvm::Mode;
  ModeGuidance g;
  g.ref.r_I_m = nav_.r_I_m;
  switch (mode) {
    case Mode::kEngineOff:
      g.thrust_cmd_N = 0.0;
      g.engine = modes_.EngineRequest() == msg::EngineRequest::kShutdown ? msg::EngineRequest::kShutdown
                                                                        : msg::EngineRequest::kNone;
      break;
    case Mode::kEngineStartup:
      g.thrust_cmd_N = lim.thrust_min_N;
      // Keep asking until the engine controller has started (a lost command must not matter).
      g.engine = f.engine_state == msg::EngineState::kOff ? msg::EngineRequest::kStart
                                                          : msg::EngineRequest::kNone;
      break;
    case Mode::kTakeoff:
      g.ref = guidance::TakeoffReference(takeoff_, targets_.TakeoffPad_I_m(), nav_);
      g.controlled = true;
      break;
    case Mode::kOptimal:
      if (active_.valid) {
        const double tp = NsToSeconds(f.t_ns - active_.t0_ns);
        const guidance::TrajectoryPoint p = guidance::Sample(active_.result.trajectory, tp);
        g.ref.r_I_m = p.r_I_m;
        g.ref.v_I_mps = p.v_I_mps;
        const Vec3 g_I(-params_.control.gravity_mps2, 0.0, 0.0);
        g.ref.a_I_mps2 = p.mass_kg > 0.0 ? Vec3(p.thrust_I_N / p.mass_kg + g_I) : Vec3::Zero();
        g.plan_time_s = tp;
      } else {
        g.ref.v_I_mps = Vec3::Zero();  // no plan (cannot happen by the table): hold position
      }
      g.controlled = true;
      break;
    case Mode::kLanding:
      g.height_above_pad_m = nav_.r_I_m.x() - targets_.LandingPad_I_m().x();
      if ((targets_.Emergency() || declared_ == mvm::Declared::kFuelShort) &&
          nav_.r_I_m.x() - targets_.LandingPad_I_m().x() > params_.landing.start_altitude_m) {
        guidance::LandingParams fast = landing_;
        fast.descent_rate_mps = params_.landing.emergency_descent_rate_mps;
        g.ref = guidance::LandingReference(fast, targets_.LandingPad_I_m(), nav_, targets_.PadReachable());
      } else if (braking_descent_) {
        // After a thrust loss (hand-over or cannot_brake): brake along the profile, then touch down.
        guidance::BrakingDescentParams bp;
        bp.touchdown_speed_mps = params_.landing.descent_rate_mps;
        bp.gravity_mps2 = params_.control.gravity_mps2;
        bp.engine_lag_s = vehicle_.engine.time_constant_s;
        const double a_now = nav_.mass_kg > 0.0 && nav_.thrust_N > 0.0
                                 ? nav_.thrust_N / nav_.mass_kg - bp.gravity_mps2
                                 : 0.0;
        const guidance::BrakingDescent b = guidance::BrakingDescentReference(
            bp, *g.height_above_pad_m, nav_.v_I_mps.x(), nav_.mass_kg, lim.thrust_max_N, a_now);
        g.ref = guidance::LandingReference(landing_, targets_.LandingPad_I_m(), nav_,
                                           targets_.PadReachable());
        g.ref.v_I_mps.x() = -b.v_down_ref_mps;
        g.ref.a_I_mps2.x() = b.a_up_ref_mps2;
      } else if (targets_.Diverting()) {
        // Hover-taxi to the pad (velocity reference, slowing within 2 s of it), then land.
        const Vec3& pad = targets_.LandingPad_I_m();
        const Eigen::Vector2d d(pad.y() - nav_.r_I_m.y(), pad.z() - nav_.r_I_m.z());
        const double dist_m = d.norm();
        const double speed_mps = std::min(params_.landing.divert_speed_mps, 0.5 * dist_m);
        g.ref.r_I_m = nav_.r_I_m;
        g.ref.v_I_mps = Vec3(0.0, 0.0, 0.0);
        if (dist_m > 0.0) {
          g.ref.v_I_mps.y() = d.x() / dist_m * speed_mps;
          g.ref.v_I_mps.z() = d.y() / dist_m * speed_mps;
        }
        g.ref.a_I_mps2 = Vec3::Zero();
      } else {
        g.ref = guidance::LandingReference(landing_, targets_.LandingPad_I_m(), nav_,
                                           targets_.PadReachable());
      }
      g.controlled = true;
      break;
    case Mode::kIdle:
      g.thrust_cmd_N = lim.thrust_min_N;
      break;
  }
  return g;
}

// The safe action of each declaration, by the mode it was declared in (docs/flight_sw.md).
namespace {
const char* SafeAction(mvm::Declared why, mvm::Mode m) {
  using mvm::Declared;
  using mvm::Mode;
  const bool on_ground = m == Mode::kEngineOff || m == Mode::kEngineStartup || m == Mode::kIdle;
  switch (why) {
    case Declared::kThrustBelowWeight:
    case Declared::kFuelShort:
      return on_ground ? "no_takeoff" : "vertical_landing";
    case Declared::kMinThrustAboveWeight:
      return on_ground ? "engine_shutdown" : "flight_termination";
    case Declared::kUnreachable:
      return "min_error_landing";
    case Declared::kCannotBrake:
      return "vertical_landing";  // full braking where the vehicle is (landing guidance, 0.5 m/s)
    case Declared::kNone:
      break;
  }
  return "";
}
}  // namespace

void FlightSoftware::Declare(mvm::Declared why, TimeNs t_ns, const char* safe_action) {
  if (declared_ != mvm::Declared::kNone && declared_ != mvm::Declared::kUnreachable) return;
  if (why == mvm::Declared::kUnreachable && declared_ == mvm::Declared::kUnreachable) return;
  declared_ = why;
  if (why == mvm::Declared::kCannotBrake) braking_descent_ = true;
  const bool stop_plans = why != mvm::Declared::kUnreachable;  // a min-error plan is still flown
  if (stop_plans) {
    targets_.DeclareInfeasible();
    outstanding_.active = false;
    outbox_.reset();
    have_result_ = false;
  }
  Event(MakeMvmEvent(t_ns, MvmEventKind::kInfeasible, ModeCode(), ModeCode(), mvm::DeclaredName(why),
                     safe_action != nullptr ? safe_action : SafeAction(why, modes_.Current()),
                     LandingPad()));
}

void FlightSoftware::MonitorFeasibility(const msg::SensorFrame& f) {
  mvm::MonitorInput in;
  in.t_ns = f.t_ns;
  in.engine_running = f.engine_state == msg::EngineState::kRunning;
  in.limits = limits_;
  in.mass_kg = nav_.mass_kg;
  const mvm::Mode m = modes_.Current();
  in.in_flight = m == mvm::Mode::kTakeoff || m == mvm::Mode::kOptimal || m == mvm::Mode::kLanding;
  in.height_m = nav_.r_I_m.x() - targets_.LandingPad_I_m().x();
  in.v_up_mps = nav_.v_I_mps.x();
  const bool descending = (m == mvm::Mode::kOptimal && active_.valid &&
                           active_.spec.phase == mvm::Phase::kDescent) ||
                          m == mvm::Mode::kLanding;
  const bool loss = ThrustLossReported();
  if (loss && thrust_loss_since_ns_ < 0) thrust_loss_since_ns_ = f.t_ns;
  // Judged from the state the loss found (a soft landing exists or not), not later along the
  // braking descent, whose own profile is the answer then.
  in.braking_judged = descending && loss &&
                      f.t_ns - thrust_loss_since_ns_ <= SecondsToNs(params_.monitor.cannot_brake_window_s);
  in.braking = BrakingModelNow();
  in.thrust_now_N = nav_.thrust_N;
  const mvm::Declared why = monitor_.Update(in);
  if (why != mvm::Declared::kNone) Declare(why, f.t_ns);
}

bool FlightSoftware::ThrustLossReported() const {
  // The engine status reports a maximum below the design one (a thrust-range, efficiency or
  // engine-out fault); a hidden loss is the thrust-gain estimate's business, not this check's.
  return limits_.thrust_max_N > 0.0 &&
         limits_.thrust_max_N < vehicle_.engine.thrust_max_N * (1.0 - params_.replan.thrust_change_fraction);
}

TimeNs FlightSoftware::ActivePlanEnd_ns() const {
  return active_.t0_ns + SecondsToNs(active_.result.trajectory.points.back().t_s);
}

void FlightSoftware::CheckBrakingHandover(const msg::SensorFrame& f) {
  brake_now_ = false;
  if (modes_.Current() != mvm::Mode::kOptimal || !active_.valid ||
      active_.spec.phase != mvm::Phase::kDescent || declared_ != mvm::Declared::kNone ||
      f.engine_state != msg::EngineState::kRunning || !ThrustLossReported()) {
    return;
  }
  // Only a plan that asks, from now on, for more thrust than there is (a replan after the fault
  // respects the new range; a plan that kept a thrust reserve may still be flown as it is).
  const double t_plan_s = NsToSeconds(f.t_ns - active_.t0_ns);
  double plan_max_N = 0.0;
  const auto& pts = active_.result.trajectory.points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool ahead = pts[i].t_s >= t_plan_s || (i + 1 < pts.size() && pts[i + 1].t_s > t_plan_s);
    if (ahead) plan_max_N = std::max(plan_max_N, pts[i].thrust_I_N.norm());
  }
  if (!(plan_max_N > limits_.thrust_max_N * (1.0 + params_.replan.thrust_change_fraction))) return;
  // (a) No replan will come (the target manager's rule): the plan in use cannot be trusted.
  const bool no_replan = ActivePlanEnd_ns() - f.t_ns <= SecondsToNs(params_.replan.min_remaining_s);
  // (b) No plan reaches the landing box: braking at once with the thrust a plan may use (vane-loss
  // and altitude derated, as the guidance problem does; the plan model has no engine lag) falls
  // below the box before it is slow enough. Ideal braking, so a certificate that no plan exists: with
  // the engine's lag it also handed over descents a replan could still fly (fig9c: 19.5 m of drop
  // for 19.3 m, while the propulsion-fault plan flew it).
  const double h_m = nav_.r_I_m.x() - targets_.LandingPad_I_m().x();
  const double plan_thrust_N = (1.0 - vehicle_.engine.nu_D) *
                               (1.0 - vehicle_.engine.beta_per_m * std::max(nav_.r_I_m.x(), 0.0)) *
                               limits_.thrust_max_N;
  const double drop_m = mvm::IdealBrakingDrop_m(params_.control.gravity_mps2, nav_.mass_kg,
                                                nav_.v_I_mps.x(), plan_thrust_N,
                                                params_.landing.descent_rate_mps);
  if (no_replan || drop_m > h_m - params_.landing.start_altitude_m) {
    brake_now_ = true;
    brake_drop_m_ = drop_m;
  }
}

mvm::BrakingModel FlightSoftware::BrakingModelNow() const {
  mvm::BrakingModel m = mvm::BrakingModelOf(vehicle_, params_.control.gravity_mps2);
  // A range scaled as a whole (efficiency, engine out) scales the spool rate of produced thrust
  // too; a range cut (thrust_range) leaves the engine's own rate.
  const double r_max = limits_.thrust_max_N / vehicle_.engine.thrust_max_N;
  const double r_min = vehicle_.engine.thrust_min_N > 0.0 ? limits_.thrust_min_N / vehicle_.engine.thrust_min_N : r_max;
  if (r_max > 0.0 && r_max < 1.0 && std::fabs(r_min - r_max) <= 0.01 * r_max) m.thrust_rate_max_Nps *= r_max;
  return m;
}

void FlightSoftware::UpdateLanding(TimeNs t_ns) {
  if (const auto d = targets_.UpdateLanding(t_ns, nav_.r_I_m, nav_.mass_kg)) {
    ++(d->accepted ? counters_.retargets_accepted : counters_.retargets_rejected);
    if (d->accepted && targets_.Diverting()) ++counters_.diverts;
    MvmEvent e = MakeMvmEvent(t_ns, MvmEventKind::kRetarget, ModeCode(), ModeCode(),
                              d->accepted ? "accepted" : "rejected", d->reason,
                              static_cast<std::int16_t>(d->pad));
    e.value_m = d->distance_m;
    Event(e);
  }
  if (targets_.UpdateDivert(nav_.r_I_m)) {
    Event(MakeMvmEvent(t_ns, MvmEventKind::kRetarget, ModeCode(), ModeCode(), "divert_done", "",
                       LandingPad()));
  }
}

// Optimal guidance: the target manager decides on replanning (plans start at t_apply).
void FlightSoftware::Replan(TimeNs t_ns) {
  mvm::TargetManagerInput in;
  in.t_ns = t_ns;
  in.r_I_m = nav_.r_I_m;
  in.v_I_mps = nav_.v_I_mps;
  in.mass_kg = nav_.mass_kg;
  in.limits = limits_;
  in.request_outstanding = outstanding_.active;
  in.plan = &active_.result.trajectory;
  in.plan_t0_ns = active_.t0_ns;
  auto spec = targets_.Update(in);
  if (!spec) return;
  if (spec->phase == mvm::Phase::kDescent && mvm::BeyondRange(spec->problem)) {
    // No plan to this pad can be flown (docs/flight_sw.md, "Declared infeasibility"): say so, and land
    // on the closest abort pad through the emergency landing (the solver-failure path of mode 2).
    Declare(mvm::Declared::kUnreachable, t_ns, "abort_pad_landing");
    abort_to_pad_ = true;  // raised as a solver failure at the next period's guards
    return;
  }
  Issue(*spec, t_ns);
}

void FlightSoftware::WriteLog(const msg::SensorFrame& f, const msg::ActuatorCommand& cmd,
                              const ModeGuidance& g, const control::ControlOutput& out) {
  const bool controlled = g.controlled;
  log_.t_ns = f.t_ns;
  log_.step = f.step;
  log_.mode = cmd.mode;
  log_.phase = static_cast<std::uint8_t>(targets_.CurrentPhase());
  log_.engine_request = static_cast<std::uint8_t>(cmd.engine);
  log_.engine_state = static_cast<std::uint8_t>(f.engine_state);
  log_.r_I_m = nav_.r_I_m;
  log_.v_I_mps = nav_.v_I_mps;
  log_.mass_kg = nav_.mass_kg;
  log_.tilt_rad = TiltAngle(nav_.q_BI);
  log_.r_ref_I_m = controlled ? g.ref.r_I_m : nav_.r_I_m;
  log_.v_ref_I_mps = controlled ? g.ref.v_I_mps : nav_.v_I_mps;
  log_.a_ref_I_mps2 = controlled ? g.ref.a_I_mps2 : Vec3::Zero();
  log_.err_r_I_m = nav_.r_I_m - log_.r_ref_I_m;
  log_.err_v_I_mps = nav_.v_I_mps - log_.v_ref_I_mps;
  log_.thrust_cmd_N = cmd.thrust_cmd_N;
  log_.vane_pitch_rad = cmd.vane_pitch_rad;
  log_.vane_yaw_rad = cmd.vane_yaw_rad;
  log_.vane_roll_rad = cmd.vane_roll_rad;
  log_.force_des_I_N = controlled ? out.force_des_I_N : Vec3::Zero();
  log_.tilt_cmd_rad = controlled ? out.tilt_cmd_rad : 0.0;
  log_.saturated = controlled && out.saturated ? 1 : 0;
  log_.pad_reachable = targets_.PadReachable() ? 1 : 0;
  log_.landing_pad = LandingPad();
  log_.active_plan_id = active_.valid ? active_.id : 0;
  log_.plan_time_s = g.plan_time_s;
  log_.outstanding_plan_id = outstanding_.active ? outstanding_.id : 0;
  log_.events_total = static_cast<std::uint32_t>(events_.size() + counters_.events_dropped);
}

// ---- plans -------------------------------------------------------------------------------------

void FlightSoftware::Issue(const mvm::PlanSpec& spec, TimeNs t_ns) {
  guidance::PlanRequest req;
  req.id = ++next_id_;
  req.t_request_ns = t_ns;
  req.t_apply_ns = spec.t_apply_ns;
  req.problem = spec.problem;
  req.reason = mvm::ReasonName(spec.reason);
  if (outbox_.has_value()) ++counters_.requests_overwritten;
  outbox_ = req;
  outstanding_.active = true;
  outstanding_.id = req.id;
  outstanding_.t_request_ns = t_ns;
  outstanding_.spec = spec;
  ++counters_.plans_requested;
  log_.solver_event = SolverEvent::kRequested;
  log_.solver_event_plan_id = req.id;
  Event(MakeMvmEvent(t_ns, MvmEventKind::kPlanRequested, ModeCode(), ModeCode(), req.reason,
                     mvm::PhaseName(spec.phase), LandingPad(), {req.id, req.t_apply_ns, 0.0, 0}));
}

std::optional<guidance::PlanRequest> FlightSoftware::TakePlanRequest() {
  std::optional<guidance::PlanRequest> r;
  r.swap(outbox_);
  return r;
}

void FlightSoftware::OfferPlanResult(guidance::PlanResult&& result) {
  if (!outstanding_.active || result.id != outstanding_.id || have_result_) {
    ++counters_.plans_discarded;
    Event(MakeMvmEvent(last_t_ns_, MvmEventKind::kPlanDiscarded, -1, -1, "stale_id", "", -1,
                       {result.id, 0, 0.0, 0}));
    return;
  }
  // The previous content of result_ (an old plan) is released here, outside the cyclic path.
  result_ = std::move(result);
  result_.t_apply_ns = outstanding_.spec.t_apply_ns;
  have_result_ = true;
}

bool FlightSoftware::WaitingForPlanAt(TimeNs t_ns) const {
  return outstanding_.active && !have_result_ && outstanding_.spec.t_apply_ns <= t_ns;
}

void FlightSoftware::HandleDueResult(TimeNs t_ns) {
  if (!have_result_ || t_ns < result_.t_apply_ns) return;
  have_result_ = false;
  outstanding_.active = false;
  const mvm::PlanSpec& spec = outstanding_.spec;
  const bool first = spec.reason == mvm::ReplanReason::kFirstPlan ||
                     spec.reason == mvm::ReplanReason::kRetry;
  const bool injected = params_.inject_solver_failure && t_ns >= params_.inject_solver_failure_ns;
  const bool late = !first && t_ns > result_.t_apply_ns + SecondsToNs(params_.replan.late_plan_max_s);
  const guidance::SolveResult& r = result_.result;
  const MvmEventPlan plan{result_.id, result_.t_apply_ns, r.solve_ms, r.iterations};
  const std::int16_t pad = LandingPad();
  log_.solver_event_plan_id = result_.id;

  if (late) {
    ++counters_.plans_discarded;
    Event(MakeMvmEvent(t_ns, MvmEventKind::kPlanDiscarded, ModeCode(), ModeCode(), "late", "", pad,
                       plan));
    log_.solver_event = SolverEvent::kDiscarded;
    targets_.OnPlanRejected(spec);
    return;
  }
  if (injected || !guidance::IsFlyable(r)) {
    ++counters_.plans_failed;
    Event(MakeMvmEvent(t_ns, MvmEventKind::kPlanFailed, ModeCode(), ModeCode(),
                       injected ? "injected_failure" : guidance::ToString(r.status),
                       mvm::ReasonName(spec.reason), pad, plan));
    log_.solver_event = SolverEvent::kFailed;
    const mvm::Mode m = modes_.Current();
    // The solver's certificate names a thrust infeasibility: declare it (the safe action, no retries).
    if (!injected && r.status == guidance::SolveStatus::kInfeasible &&
        (r.infeasibility == guidance::Infeasibility::kThrustBelowWeight ||
         r.infeasibility == guidance::Infeasibility::kMinThrustAboveWeight)) {
      Declare(r.infeasibility == guidance::Infeasibility::kThrustBelowWeight
                  ? mvm::Declared::kThrustBelowWeight
                  : mvm::Declared::kMinThrustAboveWeight,
              t_ns);
      return;
    }
    if (m == mvm::Mode::kEngineStartup) {
      if (first_plan_retries_left_ > 0) {
        --first_plan_retries_left_;
        mvm::PlanSpec retry = targets_.FirstPlan(t_ns, nav_.mass_kg, limits_);
        retry.reason = mvm::ReplanReason::kRetry;
        retry.t_apply_ns = t_ns;
        Issue(retry, t_ns);
      }
    } else if (m == mvm::Mode::kTakeoff || m == mvm::Mode::kOptimal) {
      solver_failure_ = true;
    }
    return;
  }

  // Swap (never assign) so that no plan memory is freed or allocated here.
  std::swap(retired_, active_);
  active_.valid = true;
  active_.id = result_.id;
  active_.t0_ns = result_.t_apply_ns;
  active_.spec = spec;
  std::swap(active_.result, result_.result);
  ++counters_.plans_applied;
  Event(MakeMvmEvent(t_ns, MvmEventKind::kPlanApplied, ModeCode(), ModeCode(),
                     guidance::ToString(active_.result.kind), mvm::ReasonName(spec.reason), pad, plan));
  log_.solver_event = SolverEvent::kApplied;
  log_.last_solve_iterations = active_.result.iterations;
  if (first) {
    first_plan_ready_ = true;  // anchored in time when optimal guidance begins
  } else {
    LogPadStatus(targets_.OnPlanApplied(spec, active_.result, active_.t0_ns), t_ns);
  }
}

void FlightSoftware::LogPadStatus(mvm::PadStatus status, TimeNs t_ns) {
  if (status == mvm::PadStatus::kNotDescent) return;
  const bool min_error = active_.result.kind == guidance::ProblemKind::kMinLandingError;
  if (!min_error) return;  // a min-fuel descent plan ends on the pad by construction
  // Why landing guidance will (not) hold the pad: the min-error plan's miss against kPadReachedTol_m.
  MvmEvent e = MakeMvmEvent(t_ns, MvmEventKind::kPadStatus, ModeCode(), ModeCode(),
                            status == mvm::PadStatus::kReached ? "reached" : "unreachable",
                            "min_error_plan_miss", LandingPad(), {active_.id, active_.t0_ns, 0.0, 0});
  e.value_m = active_.result.landing_error_m;
  Event(e);
  if (status == mvm::PadStatus::kUnreachable) Declare(mvm::Declared::kUnreachable, t_ns);
}

// ---- helpers -----------------------------------------------------------------------------------

void FlightSoftware::Event(const MvmEvent& e) {
  if (events_.size() < kEventCapacity) {
    events_.push_back(e);
  } else {
    ++counters_.events_dropped;
  }
}

std::int8_t FlightSoftware::ModeCode() const { return Code(modes_.Current()); }

std::int16_t FlightSoftware::LandingPad() const {
  return static_cast<std::int16_t>(targets_.LandingPadIndex());
}

}  // namespace fsvf::fsw
