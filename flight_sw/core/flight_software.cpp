#include "flight_sw/core/flight_software.hpp"

#include <algorithm>
#include <utility>

#include "common/math/rotation.hpp"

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

}  // namespace

FlightSoftware::FlightSoftware(const VehicleParams& design_model, const FlightSwParams& params)
    : vehicle_(design_model),
      params_(params),
      controller_(design_model, params.control),
      targets_(design_model, params),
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

void FlightSoftware::Event(const MvmEvent& e) {
  if (events_.size() < kEventCapacity) {
    events_.push_back(e);
  } else {
    ++counters_.events_dropped;
  }
}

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
  MvmEvent e;
  e.t_ns = t_ns;
  e.kind = MvmEventKind::kPlanRequested;
  e.from_mode = e.to_mode = static_cast<std::int8_t>(mvm::ModeCode(selector_.Current()));
  e.what = req.reason;
  e.detail = mvm::PhaseName(spec.phase);
  e.plan_id = req.id;
  e.t_apply_ns = req.t_apply_ns;
  e.pad = static_cast<std::int16_t>(targets_.LandingPadIndex());
  Event(e);
}

std::optional<guidance::PlanRequest> FlightSoftware::TakePlanRequest() {
  std::optional<guidance::PlanRequest> r;
  r.swap(outbox_);
  return r;
}

void FlightSoftware::OfferPlanResult(guidance::PlanResult&& result) {
  if (!outstanding_.active || result.id != outstanding_.id || have_result_) {
    ++counters_.plans_discarded;
    MvmEvent e;
    e.t_ns = last_t_ns_;
    e.kind = MvmEventKind::kPlanDiscarded;
    e.what = "stale_id";
    e.plan_id = result.id;
    Event(e);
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

  MvmEvent e;
  e.t_ns = t_ns;
  e.from_mode = e.to_mode = static_cast<std::int8_t>(mvm::ModeCode(selector_.Current()));
  e.plan_id = result_.id;
  e.t_apply_ns = result_.t_apply_ns;
  e.value = r.solve_ms;
  e.iterations = r.iterations;
  e.pad = static_cast<std::int16_t>(targets_.LandingPadIndex());
  log_.solver_event_plan_id = result_.id;

  if (late) {
    ++counters_.plans_discarded;
    e.kind = MvmEventKind::kPlanDiscarded;
    e.what = "late";
    Event(e);
    log_.solver_event = SolverEvent::kDiscarded;
    targets_.OnPlanRejected(spec);
    return;
  }
  if (injected || !guidance::IsFlyable(r)) {
    ++counters_.plans_failed;
    e.kind = MvmEventKind::kPlanFailed;
    e.what = injected ? "injected_failure" : guidance::ToString(r.status);
    e.detail = mvm::ReasonName(spec.reason);
    Event(e);
    log_.solver_event = SolverEvent::kFailed;
    const mvm::Mode m = selector_.Current();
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
  e.kind = MvmEventKind::kPlanApplied;
  e.what = guidance::ToString(active_.result.kind);
  e.detail = mvm::ReasonName(spec.reason);
  Event(e);
  log_.solver_event = SolverEvent::kApplied;
  log_.last_solve_ms = active_.result.solve_ms;
  log_.last_solve_iterations = active_.result.iterations;
  if (first) {
    first_plan_ready_ = true;  // anchored in time when optimal guidance begins
  } else {
    targets_.OnPlanApplied(spec, active_.result, active_.t0_ns);
  }
}

void FlightSoftware::Perform(mvm::Action a, TimeNs t_ns) {
  switch (a) {
    case mvm::Action::kNone:
    case mvm::Action::kBeginTakeoff:
    case mvm::Action::kBeginLanding:
    case mvm::Action::kEnterIdle:
      break;
    case mvm::Action::kStartEngine:
      engine_request_ = msg::EngineRequest::kStart;
      Issue(targets_.FirstPlan(t_ns, nav_.mass_kg, limits_), t_ns);
      break;
    case mvm::Action::kBeginOptimal:
      // The first plan starts where takeoff guidance hands over: now.
      active_.t0_ns = t_ns;
      targets_.OnPlanApplied(active_.spec, active_.result, t_ns);
      break;
    case mvm::Action::kEmergencyLanding: {
      const int pad = targets_.BeginEmergency(nav_.r_I_m);
      // No more plans: cancel the outstanding request; a late result will be discarded.
      outstanding_.active = false;
      outbox_.reset();
      have_result_ = false;
      MvmEvent e;
      e.t_ns = t_ns;
      e.kind = MvmEventKind::kEmergency;
      e.from_mode = e.to_mode = static_cast<std::int8_t>(mvm::ModeCode(selector_.Current()));
      e.what = "closest_abort_pad";
      e.pad = static_cast<std::int16_t>(pad);
      Event(e);
      break;
    }
    case mvm::Action::kShutdownEngine:
      engine_request_ = msg::EngineRequest::kShutdown;
      break;
  }
}

void FlightSoftware::Raise(mvm::Signal s, TimeNs t_ns) {
  const auto tr = selector_.Apply(s, t_ns);
  if (!tr) return;
  MvmEvent e;
  e.t_ns = t_ns;
  e.kind = MvmEventKind::kTransition;
  e.from_mode = static_cast<std::int8_t>(mvm::ModeCode(tr->from));
  e.to_mode = static_cast<std::int8_t>(mvm::ModeCode(tr->to));
  e.what = mvm::SignalName(tr->signal);
  e.detail = mvm::ActionName(tr->action);
  e.pad = static_cast<std::int16_t>(targets_.LandingPadIndex());
  Event(e);
  Perform(tr->action, t_ns);
}

bool FlightSoftware::Touchdown(const msg::SensorFrame& f) const {
  return airborne_seen_ && (f.touchdown != 0 || f.on_ground != 0);
}

msg::ActuatorCommand FlightSoftware::Step(const msg::SensorFrame& f) noexcept {
  using mvm::Mode;
  using mvm::Signal;
  const TimeNs t = f.t_ns;
  if (counters_.steps > 0 && t <= last_t_ns_) ++counters_.non_monotonic_frames;
  last_t_ns_ = t;
  ++counters_.steps;
  log_.solver_event = SolverEvent::kNone;
  log_.solver_event_plan_id = 0;

  nav_ = gnc::FromSensorFrame(f);
  limits_ = gnc::LimitsFromSensorFrame(f);
  if (nav_.mass_kg <= 0.0) nav_.mass_kg = vehicle_.mass.mass_wet_kg;
  gnc::EngineLimits lim = limits_;
  if (!(lim.thrust_max_N > lim.thrust_min_N && lim.thrust_max_N > 0.0)) {
    lim = {vehicle_.engine.thrust_min_N, vehicle_.engine.thrust_max_N,
           vehicle_.vanes.deflection_max_rad};
  }

  solver_failure_ = false;
  HandleDueResult(t);

  // Signals, evaluated on this frame, fed in a fixed order (each against the mode it finds).
  const Mode m0 = selector_.Current();
  const bool flying = m0 == Mode::kTakeoff || m0 == Mode::kOptimal || m0 == Mode::kLanding;
  if (flying && f.on_ground == 0 && nav_.r_I_m.x() > targets_.TakeoffPad_I_m().x() + 0.5) {
    airborne_seen_ = true;
  }
  if (params_.inject_solver_failure && !injection_done_ && t >= params_.inject_solver_failure_ns &&
      m0 == Mode::kOptimal) {
    injection_done_ = true;
    solver_failure_ = true;
    MvmEvent e;
    e.t_ns = t;
    e.kind = MvmEventKind::kPlanFailed;
    e.from_mode = e.to_mode = static_cast<std::int8_t>(mvm::ModeCode(m0));
    e.what = "injected_failure";
    Event(e);
    log_.solver_event = SolverEvent::kFailed;
  }
  if (f.engine_state == msg::EngineState::kFailed && m0 != Mode::kEngineOff) {
    if (!engine_failure_logged_) {
      engine_failure_logged_ = true;
      MvmEvent e;
      e.t_ns = t;
      e.kind = MvmEventKind::kEngineFailure;
      e.from_mode = e.to_mode = static_cast<std::int8_t>(mvm::ModeCode(m0));
      e.what = "engine_failed";
      Event(e);
    }
    Raise(Signal::kEngineFailure, t);
  }
  if (!start_issued_ && t >= params_.engine_start_time_ns) {
    start_issued_ = true;
    Raise(Signal::kStartCommand, t);
  }
  if (params_.has_shutdown_command && !shutdown_issued_ && t >= params_.shutdown_command_ns) {
    shutdown_issued_ = true;
    Raise(Signal::kShutdownCommand, t);
  }
  if (selector_.Current() == Mode::kEngineStartup) {
    if (first_plan_ready_ && f.engine_state == msg::EngineState::kRunning) {
      Raise(Signal::kFirstTrajectoryReady, t);
    } else if (t - selector_.ModeEntryTime() >= params_.startup_timeout_ns) {
      Raise(Signal::kStartupTimeout, t);
    }
  }
  if (selector_.Current() == Mode::kTakeoff &&
      nav_.r_I_m.x() >= targets_.TakeoffPad_I_m().x() + params_.takeoff.end_altitude_m) {
    Raise(Signal::kTakeoffAltitudeReached, t);
  }
  if (solver_failure_) Raise(Signal::kSolverFailure, t);
  if (selector_.Current() == Mode::kOptimal && active_.valid &&
      active_.spec.phase == mvm::Phase::kDescent) {
    const double h = nav_.r_I_m.x() - targets_.LandingPad_I_m().x();
    const TimeNs t_end =
        active_.t0_ns + SecondsToNs(active_.result.trajectory.points.back().t_s);
    if (h <= params_.landing.start_altitude_m || t >= t_end) {
      Raise(Signal::kLandingAltitudeReached, t);
    }
  }
  if (Touchdown(f)) Raise(Signal::kTouchdown, t);
  if (selector_.Current() == Mode::kIdle &&
      t - selector_.ModeEntryTime() >= params_.idle_time_ns) {
    Raise(Signal::kIdleTimeout, t);
  }

  // Guidance and control for the mode we are now in.
  const Mode mode = selector_.Current();
  msg::ActuatorCommand cmd;
  cmd.t_ns = t;
  cmd.step = f.step;
  cmd.mode = static_cast<std::int8_t>(mvm::ModeCode(mode));
  gnc::PositionReference ref;
  ref.r_I_m = nav_.r_I_m;
  bool controlled = false;
  log_.plan_time_s = 0.0;
  switch (mode) {
    case Mode::kEngineOff:
      cmd.thrust_cmd_N = 0.0;
      cmd.engine = engine_request_ == msg::EngineRequest::kShutdown ? msg::EngineRequest::kShutdown
                                                                   : msg::EngineRequest::kNone;
      break;
    case Mode::kEngineStartup:
      cmd.thrust_cmd_N = lim.thrust_min_N;
      // Keep asking until the engine controller has started (a lost command must not matter).
      cmd.engine = f.engine_state == msg::EngineState::kOff ? msg::EngineRequest::kStart
                                                            : msg::EngineRequest::kNone;
      break;
    case Mode::kTakeoff:
      ref = guidance::TakeoffReference(takeoff_, targets_.TakeoffPad_I_m(), nav_);
      controlled = true;
      break;
    case Mode::kOptimal:
      if (active_.valid) {
        const double tp = NsToSeconds(t - active_.t0_ns);
        const guidance::TrajectoryPoint p = guidance::Sample(active_.result.trajectory, tp);
        ref.r_I_m = p.r_I_m;
        ref.v_I_mps = p.v_I_mps;
        const Vec3 g_I(-params_.control.gravity_mps2, 0.0, 0.0);
        ref.a_I_mps2 = p.mass_kg > 0.0 ? Vec3(p.thrust_I_N / p.mass_kg + g_I) : Vec3::Zero();
        log_.plan_time_s = tp;
      } else {
        ref.v_I_mps = Vec3::Zero();  // no plan (cannot happen by the table): hold position
      }
      controlled = true;
      break;
    case Mode::kLanding:
      if (targets_.Emergency() &&
          nav_.r_I_m.x() - targets_.LandingPad_I_m().x() > params_.landing.start_altitude_m) {
        guidance::LandingParams fast = landing_;
        fast.descent_rate_mps = params_.landing.emergency_descent_rate_mps;
        ref = guidance::LandingReference(fast, targets_.LandingPad_I_m(), nav_, true);
      } else {
        ref = guidance::LandingReference(landing_, targets_.LandingPad_I_m(), nav_,
                                         targets_.PadReachable());
      }
      controlled = true;
      break;
    case Mode::kIdle:
      cmd.thrust_cmd_N = lim.thrust_min_N;
      break;
  }

  control::ControlOutput out;
  if (controlled) {
    out = controller_.Step(ref, nav_, lim);
    cmd.thrust_cmd_N = out.thrust_cmd_N;
    cmd.vane_pitch_rad = out.vane_pitch_rad;
    cmd.vane_yaw_rad = out.vane_yaw_rad;
    cmd.vane_roll_rad = out.vane_roll_rad;
  }

  // Optimal guidance: the target manager decides on replanning (plans start at t_apply).
  if (mode == Mode::kOptimal && active_.valid) {
    mvm::TargetManagerInput in;
    in.t_ns = t;
    in.r_I_m = nav_.r_I_m;
    in.v_I_mps = nav_.v_I_mps;
    in.mass_kg = nav_.mass_kg;
    in.limits = limits_;
    in.request_outstanding = outstanding_.active;
    in.plan = &active_.result.trajectory;
    in.plan_t0_ns = active_.t0_ns;
    if (auto spec = targets_.Update(in)) Issue(*spec, t);
  }

  // Flight log row of this period.
  log_.t_ns = t;
  log_.step = f.step;
  log_.mode = cmd.mode;
  log_.phase = static_cast<std::uint8_t>(targets_.CurrentPhase());
  log_.engine_request = static_cast<std::uint8_t>(cmd.engine);
  log_.engine_state = static_cast<std::uint8_t>(f.engine_state);
  log_.r_I_m = nav_.r_I_m;
  log_.v_I_mps = nav_.v_I_mps;
  log_.mass_kg = nav_.mass_kg;
  log_.tilt_rad = TiltAngle(nav_.q_BI);
  log_.r_ref_I_m = controlled ? ref.r_I_m : nav_.r_I_m;
  log_.v_ref_I_mps = controlled ? ref.v_I_mps : nav_.v_I_mps;
  log_.a_ref_I_mps2 = controlled ? ref.a_I_mps2 : Vec3::Zero();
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
  log_.landing_pad = static_cast<std::int16_t>(targets_.LandingPadIndex());
  log_.active_plan_id = active_.valid ? active_.id : 0;
  log_.outstanding_plan_id = outstanding_.active ? outstanding_.id : 0;
  log_.events_total = static_cast<std::uint32_t>(events_.size() + counters_.events_dropped);
  return cmd;
}

}  // namespace fsvf::fsw
