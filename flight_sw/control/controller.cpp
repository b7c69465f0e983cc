#include "flight_sw/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/math/rotation.hpp"
#include "flight_sw/control/drag_model.hpp"

namespace fsvf::control {

Controller::Controller(const VehicleParams& design_model, const ControlParams& params)
    : vehicle_(design_model),
      params_(params),
      position_(design_model, params),
      attitude_(design_model, params),
      observer_(params.disturbance_observer, params.period_s) {
  if (!(vehicle_.engine.lever_thrust_m > 0.0)) throw ConfigError("control: lever_thrust_m <= 0");
  if (!(vehicle_.vanes.roll_gain_m > 0.0)) throw ConfigError("control: roll_gain_m <= 0");
}

namespace {
bool Finite(const gnc::PositionReference& ref, const gnc::NavState& nav, const gnc::EngineLimits& l,
            const Vec3& wind) {
  return ref.r_I_m.allFinite() && ref.v_I_mps.allFinite() && ref.a_I_mps2.allFinite() &&
         nav.r_I_m.allFinite() && nav.v_I_mps.allFinite() && nav.q_BI.allFinite() &&
         nav.q_BI.squaredNorm() > 0.5 && nav.w_B_radps.allFinite() && std::isfinite(nav.mass_kg) &&
         std::isfinite(nav.thrust_N) && std::isfinite(l.thrust_min_N) &&
         std::isfinite(l.thrust_max_N) && std::isfinite(l.vane_max_rad) && wind.allFinite();
}
}  // namespace

double TouchdownTiltCap(const TouchdownAttitudeParams& params,
                        std::optional<double> height_above_pad_m, double horizontal_error_m) {
  if (!params.enabled || !height_above_pad_m || !std::isfinite(*height_above_pad_m) ||
      !std::isfinite(horizontal_error_m)) {
    return std::numeric_limits<double>::infinity();
  }
  return params.tilt_max_rad +
         params.ramp_rad_per_m * std::max(0.0, *height_above_pad_m - params.height_m) +
         params.offset_ramp_rad_per_m * std::max(0.0, horizontal_error_m - params.offset_m);
}

void Controller::ResetDisturbanceEstimate(bool airborne) {
  estimate_ = DisturbanceObserverState{};
  estimate_.start_airborne = airborne;
  thrust_gain_ = ThrustGainState{};
}

void Controller::ResetTouchdownGate() { gate_ = TouchdownGateState{}; }

ControlOutput Controller::Step(const gnc::PositionReference& ref_in, const gnc::NavState& nav,
                               const gnc::EngineLimits& limits, const Vec3& wind_est_I_mps,
                               std::optional<double> height_above_pad_m) {
  // Touchdown gate: while the vehicle is pushed near the pad the descent stops (and the touchdown
  // tilt cap is taken at the gate's height: it is not touching down, it may lean into the gust).
  gnc::PositionReference ref = ref_in;
  if (Finite(ref_in, nav, limits, wind_est_I_mps)) {
    gate_ = UpdateTouchdownGate(params_.touchdown_gate, gate_,
                                GateInput(ref_in, nav, height_above_pad_m), params_.period_s);
  } else {
    gate_.holding = false;
  }
  if (gate_.holding) ApplyGateHold(ref, height_above_pad_m);
  ControlOutput out = StepWithEstimator(ref, nav, limits, wind_est_I_mps, height_above_pad_m);
  out.touchdown_gate_holding = gate_.holding;
  return out;
}

void Controller::ApplyGateHold(gnc::PositionReference& ref,
                               std::optional<double>& height_above_pad_m) const {
  if (!height_above_pad_m) return;
  ref.v_I_mps.x() = TouchdownGateHoldVerticalSpeed(params_.touchdown_gate, *height_above_pad_m);
  height_above_pad_m = std::max(*height_above_pad_m, params_.touchdown_gate.height_m);
}

TouchdownGateInput Controller::GateInput(const gnc::PositionReference& ref, const gnc::NavState& nav,
                                         std::optional<double> height_above_pad_m) {
  TouchdownGateInput in;
  in.height_above_pad_m = height_above_pad_m;
  const Vec3 x_B_I = DcmBodyToInertial(nav.q_BI) * Vec3::UnitX();
  in.tilt_rad = std::acos(std::clamp(x_B_I.x() / x_B_I.norm(), -1.0, 1.0));
  in.rate_radps = nav.w_B_radps.norm();
  in.offset_m = std::hypot(ref.r_I_m.y() - nav.r_I_m.y(), ref.r_I_m.z() - nav.r_I_m.z());
  // Against the reference: a divert's hover-taxi moves on purpose (RTG-fault-single-0105 chattered
  // hold/resume at 2 m while taxiing at 1.5 m/s).
  in.speed_mps = std::hypot(nav.v_I_mps.y() - ref.v_I_mps.y(), nav.v_I_mps.z() - ref.v_I_mps.z());
  in.ref_speed_mps = std::hypot(ref.v_I_mps.y(), ref.v_I_mps.z());
  return in;
}

ControlOutput Controller::StepWithEstimator(const gnc::PositionReference& ref,
                                            const gnc::NavState& nav,
                                            const gnc::EngineLimits& limits,
                                            const Vec3& wind_est_I_mps,
                                            std::optional<double> height_above_pad_m) {
  if (!params_.disturbance_observer.enabled || !Finite(ref, nav, limits, wind_est_I_mps)) {
    return Evaluate(ref, nav, limits, wind_est_I_mps, Vec3::Zero(), height_above_pad_m, 1.0);
  }
  estimate_ = observer_.Correct(estimate_, nav.t_ns, nav.r_I_m, nav.v_I_mps);
  ControlOutput out = Evaluate(ref, nav, limits, wind_est_I_mps, estimate_.d_I_mps2,
                               height_above_pad_m, thrust_gain_.gain);
  out.disturbance_est_active = estimate_.airborne;
  // The thrust gain is learnt in flight only, from commands the engine could follow.
  thrust_gain_ = UpdateThrustGain(thrust_gain_, out.thrust_cmd_N, nav.thrust_N,
                                  estimate_.airborne && !out.thrust_limited,
                                  vehicle_.engine.time_constant_s,
                                  vehicle_.engine.thrust_rate_max_Nps,
                                  params_.disturbance_observer.thrust_gain_time_constant_s,
                                  params_.period_s);
  // A clipped command (tilt cone, thrust range, vanes) may not be followed: no update from it.
  estimate_ = observer_.Predict(estimate_, ModelAcceleration(nav, out), !out.saturated);
  return out;
}

ControlOutput Controller::Step(const gnc::PositionReference& ref_in, const gnc::NavState& nav,
                               const gnc::EngineLimits& limits, const Vec3& wind_est_I_mps,
                               std::optional<double> height_above_pad_m) const {
  gnc::PositionReference ref = ref_in;  // the gate as it is (not updated)
  if (gate_.holding && Finite(ref_in, nav, limits, wind_est_I_mps)) ApplyGateHold(ref, height_above_pad_m);
  ControlOutput out = Evaluate(ref, nav, limits, wind_est_I_mps, estimate_.d_I_mps2,
                               height_above_pad_m, thrust_gain_.gain);
  out.disturbance_est_active = estimate_.airborne;
  out.touchdown_gate_holding = gate_.holding && height_above_pad_m.has_value();
  return out;
}

Vec3 Controller::ModelAcceleration(const gnc::NavState& nav, const ControlOutput& out) const {
  // The produced thrust is the measured gross thrust (the command if none; it carries the spool lag
  // and a thrust-efficiency loss) less the vane loss, along the desired force after the limits: the
  // attitude loop's steady errors (an uncompensated aero moment turns the jet off f_des) are then
  // part of the estimate and cancelled too. Plus the predicted drag, and gravity.
  const double gross_N = nav.thrust_N > 0.0 ? nav.thrust_N : out.thrust_cmd_N;
  const double produced_N =
      gross_N * (1.0 - VaneLossFraction(vehicle_, out.vane_pitch_rad, out.vane_yaw_rad));
  const double f_norm = out.force_des_I_N.norm();
  const Vec3 dir_I = f_norm > 0.0 ? Vec3(out.force_des_I_N / f_norm) : Vec3::UnitX();
  const Vec3 g_I(-params_.gravity_mps2, 0.0, 0.0);
  return (produced_N * dir_I + out.drag_pred_I_N) / position_.Mass(nav) + g_I;
}

ControlOutput Controller::Evaluate(const gnc::PositionReference& ref, const gnc::NavState& nav,
                                   const gnc::EngineLimits& limits, const Vec3& wind_est_I_mps,
                                   const Vec3& disturbance_I_mps2,
                                   std::optional<double> height_above_pad_m,
                                   double thrust_gain) const {
  ControlOutput out;
  if (!Finite(ref, nav, limits, wind_est_I_mps)) {
    // Cyclic path: no exception; a status flag and a command that cannot be NaN.
    const double lo = std::isfinite(limits.thrust_min_N) ? limits.thrust_min_N : 0.0;
    const double hi = std::isfinite(limits.thrust_max_N) ? std::max(limits.thrust_max_N, lo) : lo;
    out.thrust_cmd_N = std::clamp(vehicle_.mass.mass_wet_kg * params_.gravity_mps2, lo, hi);
    out.force_des_I_N = Vec3(out.thrust_cmd_N, 0.0, 0.0);
    out.invalid_input = true;
    out.saturated = true;
    return out;
  }
  // Maximum thrust falls with altitude, T_max(h) = T_max (1 - beta h) (eq. 18); the engine status
  // reports the sea-level range.
  gnc::EngineLimits lim = limits;
  lim.thrust_max_N *= std::max(0.0, 1.0 - vehicle_.engine.beta_per_m * std::max(nav.r_I_m.x(), 0.0));
  lim.thrust_max_N = std::max(lim.thrust_max_N, lim.thrust_min_N);
  const PositionOutput pos = position_.Step(ref, nav, lim, wind_est_I_mps, disturbance_I_mps2);
  Vec3 force_I_N = pos.force_des_I_N;
  out.drag_pred_I_N = pos.drag_pred_I_N;
  out.tilt_limited = pos.tilt_limited;
  out.thrust_limited = pos.thrust_limited;

  Vec3 moment_ff = Vec3::Zero();
  if (params_.aero_moment_feedforward) {
    const double thrust_N = nav.thrust_N > 0.0 ? nav.thrust_N : force_I_N.norm();
    moment_ff = PredictDrag(vehicle_.aero, params_.air_density_kgpm3, DcmBodyToInertial(nav.q_BI),
                            nav.v_I_mps - wind_est_I_mps, thrust_N)
                    .moment_B_Nm;
  }
  auto target_attitude = [&](const Vec3& f_I_N) {
    Quat q = ThrustAxisAttitude(f_I_N);
    if (moment_ff.squaredNorm() > 0.0) {
      // Holding the moment feed-forward needs a steady vane deflection, which turns the jet away
      // from x_B: aim the deflected jet, not x_B, along the desired force (else a side force remains).
      const AllocationOutput trim = Allocate(vehicle_, f_I_N.norm(), -moment_ff, nav.thrust_N, lim);
      const Vec3 d_trim_B = ThrustDirection_B(trim.vane_pitch_rad, trim.vane_yaw_rad);
      q = QuatMultiply(q, QuatConjugate(ThrustAxisAttitude(d_trim_B)));
    }
    return q;
  };
  Quat q_target = target_attitude(force_I_N);

  // Touchdown attitude: near the pad the *body* tilt (what touches down; it differs from the force's
  // by the trim deflection of the jet, ~1.5 deg in a 10 m/s wind) is capped. In tilt-vector terms
  // (horizontal / vertical), body = force - delta with delta the jet's trim offset: the force's tilt
  // vector is moved into the disc of radius tan(cap) about delta, the vertical component kept. The
  // horizontal force lost is a drift the position loop accepts for the last metre.
  const double e_h_m = std::hypot(ref.r_I_m.y() - nav.r_I_m.y(), ref.r_I_m.z() - nav.r_I_m.z());
  const double cap_rad = TouchdownTiltCap(params_.touchdown_attitude, height_above_pad_m, e_h_m);
  if (cap_rad < params_.tilt_max_rad) {  // above the cone's angle the cone already limits (and tan wraps)
    const Vec3 x_B_I = DcmBodyToInertial(q_target) * Vec3::UnitX();
    if (x_B_I.x() > 0.1 && force_I_N.x() > 0.0 &&
        std::hypot(x_B_I.y(), x_B_I.z()) > std::tan(cap_rad) * x_B_I.x()) {
      const Eigen::Vector2d t_force(force_I_N.y() / force_I_N.x(), force_I_N.z() / force_I_N.x());
      const Eigen::Vector2d t_body(x_B_I.y() / x_B_I.x(), x_B_I.z() / x_B_I.x());
      const Eigen::Vector2d t_new =
          (t_force - t_body) + t_body * (std::tan(cap_rad) / t_body.norm());
      Vec3 f_capped(force_I_N.x(), force_I_N.x() * t_new.x(), force_I_N.x() * t_new.y());
      bool tilt_lim = false, thrust_lim = false;
      force_I_N = LimitForce(f_capped, params_.tilt_max_rad, lim.thrust_min_N, lim.thrust_max_N,
                             &tilt_lim, &thrust_lim);
      out.thrust_limited = out.thrust_limited || thrust_lim;
      out.tilt_limited = true;
      out.touchdown_tilt_limited = true;
      q_target = target_attitude(force_I_N);
    }
  }
  out.force_des_I_N = force_I_N;
  out.disturbance_est_I_mps2 = disturbance_I_mps2;
  const double f_norm = force_I_N.norm();
  out.tilt_cmd_rad = std::acos(std::clamp(force_I_N.x() / f_norm, -1.0, 1.0));
  out.torque_des_B_Nm = attitude_.Step(q_target, nav, moment_ff);

  const AllocationOutput alloc =
      Allocate(vehicle_, f_norm, out.torque_des_B_Nm, nav.thrust_N, lim);
  // A thrust gain below 1 (produced < commanded, learnt in flight) is made up by the command.
  out.thrust_cmd_N = thrust_gain == 1.0
                         ? alloc.thrust_cmd_N
                         : std::clamp(alloc.thrust_cmd_N / thrust_gain, lim.thrust_min_N,
                                      lim.thrust_max_N);
  out.vane_pitch_rad = alloc.vane_pitch_rad;
  out.vane_yaw_rad = alloc.vane_yaw_rad;
  out.vane_roll_rad = alloc.vane_roll_rad;
  out.vanes_limited = alloc.vanes_limited;
  out.thrust_limited = out.thrust_limited || alloc.thrust_limited;
  out.saturated = out.tilt_limited || out.thrust_limited || out.vanes_limited;
  return out;
}

}  // namespace fsvf::control
