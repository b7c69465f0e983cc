#include "flight_sw/mvm/target_manager.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fsvf::mvm {

const char* ReasonName(ReplanReason r) {
  switch (r) {
    case ReplanReason::kFirstPlan: return "first_plan";
    case ReplanReason::kPhaseChange: return "phase_change";
    case ReplanReason::kTrackingError: return "tracking_error";
    case ReplanReason::kPropulsionFault: return "propulsion_fault";
    case ReplanReason::kRetarget: return "retarget";
    case ReplanReason::kRetry: return "retry";
  }
  return "?";
}

const char* PhaseName(Phase p) { return p == Phase::kAscent ? "ascent" : "descent"; }

TargetManager::TargetManager(const VehicleParams& design_model, const fsw::FlightSwParams& params)
    : vehicle_(design_model), params_(params), landing_pad_(params.targets.landing_pad) {
  phase_ = params_.targets.has_ascent ? Phase::kAscent : Phase::kDescent;
}

const Vec3& TargetManager::LandingPad_I_m() const {
  return params_.targets.pads[static_cast<std::size_t>(landing_pad_)].r_I_m;
}

const Vec3& TargetManager::TakeoffPad_I_m() const {
  return params_.targets.pads[static_cast<std::size_t>(params_.targets.takeoff_pad)].r_I_m;
}

gnc::EngineLimits TargetManager::Effective(const gnc::EngineLimits& l) const {
  // Before the engine reports its ranges (engine off, starting) plan with the design model's.
  if (l.thrust_max_N > 0.0 && l.thrust_max_N > l.thrust_min_N) return l;
  return {vehicle_.engine.thrust_min_N, vehicle_.engine.thrust_max_N, vehicle_.vanes.deflection_max_rad};
}

bool TargetManager::LimitsChanged(const gnc::EngineLimits& a,
                                  const gnc::EngineLimits& b) const {
  const double f = params_.replan.thrust_change_fraction;
  auto differs = [f](double x, double y) {
    return std::fabs(x - y) > f * std::max(std::fabs(x), std::fabs(y));
  };
  return differs(a.thrust_min_N, b.thrust_min_N) || differs(a.thrust_max_N, b.thrust_max_N) ||
         differs(a.vane_max_rad, b.vane_max_rad);
}

double TargetManager::DescentThrustReserve_N(Phase phase, const gnc::EngineLimits& lim,
                                             double mass_kg) const {
  const double k = params_.guidance.descent_thrust_reserve;
  const gnc::EngineLimits design{vehicle_.engine.thrust_min_N, vehicle_.engine.thrust_max_N,
                                 vehicle_.vanes.deflection_max_rad};
  if (phase != Phase::kDescent || !(k > 0.0) || LimitsChanged(lim, design)) return 0.0;
  // The reserved plan must still brake with (1 + kReserveMinBrake) x its weight of derated thrust. A
  // vehicle that cannot keep the whole reserve keeps none: a partial one (the single at 0.4: 205 of
  // 360 N) slows every descent to ~1 m/s^2 of braking and cost more gust landings than the faults it
  // covered (campaign samples: +10 / -5 single rows; the triple +10 / -0).
  const double keep_N = (1.0 + kReserveMinBrake) * mass_kg * params_.control.gravity_mps2 /
                        (1.0 - vehicle_.engine.nu_D);
  const double reserve_N = k * lim.thrust_max_N;
  return reserve_N <= lim.thrust_max_N - keep_N ? reserve_N : 0.0;
}

guidance::OptimalProblem TargetManager::BuildProblem(Phase phase, const Vec3& r0_I_m,
                                                     const Vec3& v0_I_mps, const Vec3& thrust0_I_N,
                                                     double mass_kg,
                                                     const gnc::EngineLimits& limits) const {
  const fsw::GuidanceParams& g = params_.guidance;
  const gnc::EngineLimits lim = Effective(limits);
  guidance::OptimalProblem p;
  p.gravity_I_mps2 = Vec3(-params_.control.gravity_mps2, 0.0, 0.0);
  p.alpha_s_per_m = vehicle_.engine.alpha_s_per_m;
  p.mass_kg = mass_kg;
  // Keep the fuel of the vertical landing out of the plan (landing guidance from the descent end
  // altitude at the touchdown speed near hover, +50 %): a min-error plan burns down to its dry mass,
  // and the engine then flames out in mode 3 (fuel-short descent, docs/missions.md).
  const double landing_s =
      g.descent_final_altitude_m / std::max(params_.landing.descent_rate_mps, 1e-3);
  const double reserve_kg = 1.5 * vehicle_.engine.alpha_s_per_m * vehicle_.mass.mass_dry_kg *
                            params_.control.gravity_mps2 * landing_s;
  p.mass_dry_kg = vehicle_.mass.mass_dry_kg + reserve_kg;
  p.r0_I_m = r0_I_m;
  p.v0_I_mps = v0_I_mps;
  // The plan's node-0 thrust is fixed (the spool state): after a fault that narrowed the range it may
  // lie outside the new range the engine now clamps to; a node 0 outside the bounds made the replan
  // infeasible from its first row (numerical_failure after 300 iterations, then an emergency landing).
  p.thrust0_I_N = thrust0_I_N;
  const double t0_N = thrust0_I_N.norm();
  if (t0_N > lim.thrust_max_N && t0_N > 0.0) p.thrust0_I_N = thrust0_I_N * (lim.thrust_max_N / t0_N);
  if (t0_N < lim.thrust_min_N && t0_N > 0.0) p.thrust0_I_N = thrust0_I_N * (lim.thrust_min_N / t0_N);
  if (phase == Phase::kAscent) {
    p.rf_I_m = params_.targets.ascent_r_I_m;
    p.vf_I_mps = params_.targets.ascent_v_I_mps;
  } else {
    p.rf_I_m = LandingPad_I_m() + Vec3(g.descent_final_altitude_m, 0.0, 0.0);
    p.vf_I_mps = Vec3(-g.descent_final_speed_mps, 0.0, 0.0);
  }
  p.r_tol_m = g.r_tol_m;
  p.v_tol_mps = g.v_tol_mps;
  p.thrust_min_N = lim.thrust_min_N;
  p.thrust_max_N = lim.thrust_max_N;
  // A min-fuel descent brakes at full thrust in its last seconds; a thrust loss there, or too late to
  // replan, can no longer be braked (campaign: touchdowns at 1-5 m/s). While the engine has its full
  // range, descent plans keep a reserve (dropped by the solver when the reserved plan fails); after a
  // fault the plan uses all that is left (one fault per flight).
  p.thrust_reserve_N = DescentThrustReserve_N(phase, lim, mass_kg);
  p.thrust_rate_max_Nps = vehicle_.engine.thrust_rate_max_Nps;
  p.tilt_max_rad = g.tilt_max_rad;
  p.beta_per_m = vehicle_.engine.beta_per_m;
  p.nu_D = vehicle_.engine.nu_D;
  p.glide_apex_I_m = LandingPad_I_m();
  p.glide_slope_rad = g.glide_slope_rad;
  p.v_max_mps = g.v_max_mps;
  p.lambda1 = g.lambda1;
  p.lambda2 = g.lambda2;
  p.tf_min_s = g.tf_min_s;
  p.tf_max_s = g.tf_max_s;
  // The cone is anchored at the landing pad: it only constrains the way down.
  p.enable_glide_slope = g.enable_glide_slope && phase == Phase::kDescent;
  p.enable_max_speed = g.enable_max_speed;
  p.enable_tilt = true;
  p.enable_thrust_rate = g.enable_thrust_rate;
  p.enable_altitude_thrust = g.enable_altitude_thrust;
  p.kind = guidance::ProblemKind::kMinFuel;
  return p;
}

TargetManager::Predicted TargetManager::Predict(const guidance::Trajectory& plan, TimeNs plan_t0_ns,
                                                TimeNs now_ns, TimeNs t_apply_ns,
                                                const Vec3& r_I_m, const Vec3& v_I_mps,
                                                double mass_kg) {
  const guidance::TrajectoryPoint now = guidance::Sample(plan, NsToSeconds(now_ns - plan_t0_ns));
  const guidance::TrajectoryPoint at = guidance::Sample(plan, NsToSeconds(t_apply_ns - plan_t0_ns));
  const double lead_s = NsToSeconds(t_apply_ns - now_ns);
  const Vec3 e_r = r_I_m - now.r_I_m;
  const Vec3 e_v = v_I_mps - now.v_I_mps;
  Predicted p;
  p.r_I_m = at.r_I_m + e_r + e_v * lead_s;
  p.v_I_mps = at.v_I_mps + e_v;
  p.thrust_I_N = at.thrust_I_N;
  // Measured mass minus what the plan burns until t_apply.
  p.mass_kg = mass_kg - (now.mass_kg - at.mass_kg);
  return p;
}

PlanSpec TargetManager::FirstPlan(TimeNs now_ns, double mass_kg,
                                  const gnc::EngineLimits& limits) {
  const fsw::TakeoffConfig& to = params_.takeoff;
  const double g0 = params_.control.gravity_mps2;
  // Takeoff guidance ends over the pad at end altitude, climbing at the climb rate, near hover.
  const Vec3 r0 = TakeoffPad_I_m() + Vec3(to.end_altitude_m, 0.0, 0.0);
  const Vec3 v0(to.climb_rate_mps, 0.0, 0.0);
  const double t_takeoff_s = to.end_altitude_m / to.climb_rate_mps;
  const double m0 = mass_kg > 0.0 ? mass_kg : vehicle_.mass.mass_wet_kg;
  const double m_end = m0 - vehicle_.engine.alpha_s_per_m * m0 * g0 * t_takeoff_s;
  const Vec3 t0(m_end * g0, 0.0, 0.0);
  PlanSpec s;
  s.reason = ReplanReason::kFirstPlan;
  s.phase = params_.targets.has_ascent ? Phase::kAscent : Phase::kDescent;
  // Due when the engine reaches idle: the takeoff decision waits for it (lockstep determinism).
  s.t_apply_ns = now_ns + SecondsToNs(vehicle_.engine.startup_time_s);
  s.limits = Effective(limits);
  s.problem = BuildProblem(s.phase, r0, v0, t0, m_end, limits);
  return s;
}

PlanSpec TargetManager::Make(ReplanReason reason, Phase phase, TimeNs t_apply_ns,
                             const TargetManagerInput& in) {
  const Predicted pr =
      Predict(*in.plan, in.plan_t0_ns, in.t_ns, t_apply_ns, in.r_I_m, in.v_I_mps, in.mass_kg);
  PlanSpec s;
  s.reason = reason;
  s.phase = phase;
  s.t_apply_ns = t_apply_ns;
  s.limits = Effective(in.limits);
  s.problem = BuildProblem(phase, pr.r_I_m, pr.v_I_mps, pr.thrust_I_N, pr.mass_kg, in.limits);
  if (phase == Phase::kDescent) descent_request_out_ = true;
  return s;
}

std::optional<PlanSpec> TargetManager::Update(const TargetManagerInput& in) {
  // Retarget commands are consumed at their time even while a request is out; the replan waits.
  const auto& rts = params_.targets.retargets;
  while (next_retarget_ < static_cast<int>(rts.size()) &&
         in.t_ns >= rts[static_cast<std::size_t>(next_retarget_)].t_ns) {
    if (!emergency_ && !declared_) {
      landing_pad_ = rts[static_cast<std::size_t>(next_retarget_)].pad_index;
      pad_reachable_ = true;
      committed_min_error_ = false;
      // In ascent the descent plan will simply use the new pad, unless that plan is already being
      // solved for the old one (the phase-change request is out): then it is replanned once applied.
      retarget_replan_pending_ = phase_ == Phase::kDescent || descent_request_out_;
    }
    ++next_retarget_;
  }
  if (emergency_ || declared_ || in.request_outstanding || in.plan == nullptr || !have_plan_) return std::nullopt;

  const TimeNs lead_ns = SecondsToNs(params_.replan.planning_lead_s);
  const TimeNs t_apply = in.t_ns + lead_ns;
  const TimeNs remaining_ns = plan_end_ns_ - in.t_ns;
  const bool room = remaining_ns > SecondsToNs(params_.replan.min_remaining_s);

  if (retarget_replan_pending_) {
    retarget_replan_pending_ = false;
    return Make(ReplanReason::kRetarget, Phase::kDescent, t_apply, in);
  }
  if (phase_ == Phase::kAscent && t_apply >= plan_end_ns_) {
    return Make(ReplanReason::kPhaseChange, Phase::kDescent, t_apply, in);
  }
  if (room && LimitsChanged(Effective(in.limits), plan_limits_)) {
    return Make(ReplanReason::kPropulsionFault, phase_, t_apply, in);
  }
  // A min-error descent spends all the fuel above the landing reserve: a replan from a deviated state
  // can only predict a larger miss (fuel_short: 3 m -> 7 m -> 32 m, then a failed solve and an
  // emergency landing that ran out of fuel); the controller tracks the plan instead.
  if (room && !committed_min_error_ &&
      in.t_ns - plan_applied_ns_ >= SecondsToNs(params_.replan.min_interval_s)) {
    const guidance::TrajectoryPoint ref =
        guidance::Sample(*in.plan, NsToSeconds(in.t_ns - in.plan_t0_ns));
    const double e_r = (in.r_I_m - ref.r_I_m).norm();
    const double e_v = (in.v_I_mps - ref.v_I_mps).norm();
    if (e_r > params_.replan.tracking_error_r_m || e_v > params_.replan.tracking_error_v_mps) {
      return Make(ReplanReason::kTrackingError, phase_, t_apply, in);
    }
  }
  return std::nullopt;
}

PadStatus TargetManager::OnPlanApplied(const PlanSpec& spec, const guidance::SolveResult& result,
                                       TimeNs t0_ns) {
  descent_request_out_ = false;
  phase_ = spec.phase;
  plan_limits_ = spec.limits;
  have_plan_ = true;
  plan_applied_ns_ = t0_ns;
  const double tf_s = result.trajectory.points.empty() ? result.tf_s
                                                       : result.trajectory.points.back().t_s;
  plan_end_ns_ = t0_ns + SecondsToNs(tf_s);
  if (spec.phase != Phase::kDescent) return PadStatus::kNotDescent;
  // Only a min-error plan that misses the pad gives it up; a min-error plan that reaches it (the
  // min-fuel problem failed on the cone, say) keeps landing guidance holding the pad (defect 2).
  const bool min_error = result.kind == guidance::ProblemKind::kMinLandingError;
  committed_min_error_ = min_error;
  pad_reachable_ = !(min_error && !(result.landing_error_m < kPadReachedTol_m));
  return pad_reachable_ ? PadStatus::kReached : PadStatus::kUnreachable;
}

namespace {
double Horizontal(const Vec3& a, const Vec3& b) { return std::hypot(a.y() - b.y(), a.z() - b.z()); }
}  // namespace

std::optional<RetargetDecision> TargetManager::UpdateLanding(TimeNs t_ns, const Vec3& r_I_m,
                                                             double mass_kg) {
  std::optional<RetargetDecision> out;
  const auto& rts = params_.targets.retargets;
  const fsw::LandingConfig& l = params_.landing;
  while (next_retarget_ < static_cast<int>(rts.size()) &&
         t_ns >= rts[static_cast<std::size_t>(next_retarget_)].t_ns) {
    RetargetDecision d;
    d.pad = rts[static_cast<std::size_t>(next_retarget_)].pad_index;
    const Vec3& pad = params_.targets.pads[static_cast<std::size_t>(d.pad)].r_I_m;
    d.distance_m = Horizontal(pad, r_I_m);
    const double divert_left_m = diverting_ ? Horizontal(LandingPad_I_m(), r_I_m) : 0.0;
    const double h_m = r_I_m.x() - pad.x();
    // Fuel of the divert at hover (taxi at divert speed, 2 s to settle, the descent), 50 % margin.
    const double g0 = params_.control.gravity_mps2;
    const double t_s = d.distance_m / l.divert_speed_mps + 2.0 + std::max(h_m, 0.0) / l.descent_rate_mps;
    const double need_kg = 1.5 * vehicle_.engine.alpha_s_per_m * mass_kg * g0 * t_s;
    if (emergency_) {
      d.reason = "emergency_landing";
    } else if (declared_) {
      d.reason = "declared_infeasible";
    } else if (!(h_m > l.divert_min_height_m)) {
      d.reason = "too_low";
    } else if (d.distance_m > std::max(l.divert_max_distance_m, divert_left_m)) {
      // A pad no farther than the divert being flown is no longer a taxi than going on.
      d.reason = "too_far";
    } else if (mass_kg - vehicle_.mass.mass_dry_kg < need_kg) {
      d.reason = "fuel";
    } else {
      d.accepted = true;
      d.reason = "divert";
      landing_pad_ = d.pad;
      pad_reachable_ = true;
      committed_min_error_ = false;
      diverting_ = d.distance_m > kDivertDone_m;
    }
    ++next_retarget_;
    out = d;
  }
  return out;
}

void TargetManager::BeginLanding(const Vec3& r_I_m) {
  diverting_ = !emergency_ && !declared_ && pad_reachable_ &&
               Horizontal(LandingPad_I_m(), r_I_m) > kDivertStart_m;
}

bool TargetManager::UpdateDivert(const Vec3& r_I_m) {
  if (!diverting_ || Horizontal(LandingPad_I_m(), r_I_m) >= kDivertDone_m) return false;
  diverting_ = false;
  return true;
}

void TargetManager::DeclareInfeasible() {
  declared_ = true;
  retarget_replan_pending_ = false;
  diverting_ = false;
  pad_reachable_ = false;  // land where the vehicle is
}

bool BeyondRange(const guidance::OptimalProblem& p) {
  if (!p.enable_max_speed || !(p.v_max_mps > 0.0)) return false;
  const Vec3 d = p.rf_I_m - p.r0_I_m;
  return std::hypot(d.y(), d.z()) > kRangeSpeedFactor * p.v_max_mps * p.tf_max_s;
}

void TargetManager::OnPlanRejected(const PlanSpec& spec) {
  descent_request_out_ = false;
  // Phase change, tracking error and propulsion fault re-trigger by themselves; a retarget does not.
  if (spec.reason == ReplanReason::kRetarget && !emergency_) retarget_replan_pending_ = true;
}

int TargetManager::ClosestAbortPad(const Vec3& r_I_m) const {
  const auto& pads = params_.targets.pads;
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  auto consider = [&](int i) {
    const Vec3 d = pads[static_cast<std::size_t>(i)].r_I_m - r_I_m;
    const double h = std::hypot(d.y(), d.z());  // horizontal (East, North) distance
    if (h < best_d) {
      best_d = h;
      best = i;
    }
  };
  if (params_.targets.abort_pads.empty()) {
    for (std::size_t i = 0; i < pads.size(); ++i) consider(static_cast<int>(i));
  } else {
    for (int i : params_.targets.abort_pads) consider(i);
  }
  return best;
}

int TargetManager::BeginEmergency(const Vec3& r_I_m) {
  emergency_ = true;
  retarget_replan_pending_ = false;
  landing_pad_ = ClosestAbortPad(r_I_m);
  phase_ = Phase::kDescent;
  pad_reachable_ = true;
  return landing_pad_;
}

}  // namespace fsvf::mvm
