#include "vehicle_sim/vehicle_simulator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/math/rotation.hpp"
#include "common/params/vehicle_loader.hpp"

namespace fsvf::vsim {

const char* ToString(StepStatus s) {
  switch (s) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kIntegratorRecovered: return "integrator_recovered";
    case StepStatus::kInvalidCommand: return "invalid_command";
    case StepStatus::kInvalidTime: return "invalid_time";
  }
  return "unknown";
}

struct VehicleSimulator::Cvode {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  long last_nfe = 0;   // counters since the last (re)init, harvested incrementally
  long last_nst = 0;
  long last_netf = 0;
  double h_init = 0.0;  // 0: let CVODE estimate

  ~Cvode() {
    if (mem != nullptr) CVodeFree(&mem);
    if (nls != nullptr) SUNNonlinSolFree(nls);
    if (ls != nullptr) SUNLinSolFree(ls);
    if (A != nullptr) SUNMatDestroy(A);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

struct CvodeCallbacks {
  static int Rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<VehicleSimulator*>(user);
    const double* x = N_VGetArrayPointer(y);
    double* xd = N_VGetArrayPointer(ydot);
    Derivatives(x, self->input_, self->model_, xd);
    for (int i = 0; i < kNumStates; ++i) {
      if (!std::isfinite(xd[i])) return -1;  // unrecoverable: the caller falls back to RK4
    }
    return 0;
  }
  // One root function: airborne -> height r_up (touchdown, direction -1);
  // on the ground -> vertical force margin (liftoff, direction +1).
  static int Root(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* user) {
    auto* self = static_cast<VehicleSimulator*>(user);
    const double* x = N_VGetArrayPointer(y);
    g[0] = self->on_ground_ ? LiftoffMargin(x, self->input_, self->model_) : x[kPos];
    return 0;
  }
  static void SilentErrors(int, const char*, const char*, char*, void*) {}
};

namespace {

bool Finite(const msg::ActuatorCommand& c) {
  return std::isfinite(c.thrust_cmd_N) && std::isfinite(c.vane_pitch_rad) &&
         std::isfinite(c.vane_yaw_rad) && std::isfinite(c.vane_roll_rad);
}

Quat SmallRotation(const Vec3& rot_vec) {
  const double angle = rot_vec.norm();
  if (angle < 1e-15) return QuatIdentity();
  return QuatFromAxisAngle(rot_vec / angle, angle);
}

}  // namespace

VehicleSimulator::VehicleSimulator(const VehicleParams& vehicle, const SimMissionParams& mission)
    : vehicle_(vehicle),
      mission_(mission),
      model_(MakeModelParams(vehicle, mission.environment, mission.dispersions)),
      // Independent streams for turbulence and sensors, both derived from the mission seed.
      wind_(mission.environment.wind, TurbulenceSeed(mission.header.seed)),
      sensor_rng_(SensorSeed(mission.header.seed)) {
  ValidateVehicle(vehicle);
  if (mission.header.pads.empty()) throw std::invalid_argument("SimMissionParams: no pad");
  const InitialStateParams& init = mission.initial;
  const double m0 = init.mass_kg > 0.0 ? init.mass_kg : vehicle.mass.mass_wet_kg;
  if (m0 < vehicle.mass.mass_dry_kg || m0 > vehicle.mass.mass_wet_kg) {
    throw std::invalid_argument("SimMissionParams: initial mass outside [dry, wet]");
  }
  x_.fill(0.0);
  x_[kMass] = m0;
  mass_initial_kg_ = m0;  // fuel used counts from the mission's initial mass
  for (int i = 0; i < 3; ++i) {
    x_[kPos + i] = init.r_I_m[i];
    x_[kVel + i] = init.v_I_mps[i];
    x_[kRate + i] = init.w_B_radps[i];
  }
  const Quat q = init.q_BI.normalized();
  for (int i = 0; i < 4; ++i) x_[kQuat + i] = q[i];
  on_ground_ = init.r_I_m[0] <= 0.0;
  touchdown_armed_ = !on_ground_;  // a start in the air is a flight: its first contact is the touchdown
  if (on_ground_) {
    for (int i = 0; i < 3; ++i) x_[kVel + i] = x_[kRate + i] = 0.0;
    x_[kPos] = 0.0;
  }
  int engine_outs = 0;
  for (const FaultParams& f : mission.faults) engine_outs += f.type == FaultType::kEngineOut ? 1 : 0;
  if (engine_outs > vehicle.engine.engine_count - 1) {
    throw std::invalid_argument("SimMissionParams: more engine_out faults than engines that can stop");
  }
  thrust_min_avail_N_ = vehicle.engine.thrust_min_N;
  thrust_max_avail_N_ = vehicle.engine.thrust_max_N;
  thrust_rate_avail_Nps_ = vehicle.engine.thrust_rate_max_Nps;
  engines_running_ = vehicle.engine.engine_count;
  vane_max_avail_rad_ = vehicle.vanes.deflection_max_rad;
  if (init.engine_running) {
    engine_mode_ = EngineMode::kRunning;
    x_[kThrustGross] = init.thrust_N > 0.0 ? init.thrust_N : thrust_min_avail_N_;
  }
  wind_I_mps_ = mission.environment.wind.steady_I_mps;  // before ApplyFaults: a fault at 0 captures it
  ApplyFaults(0);
  InitCvode();
  UpdateTruth();
}

VehicleSimulator::~VehicleSimulator() = default;

void VehicleSimulator::InitCvode() {
  cv_ = std::make_unique<Cvode>();
  const IntegratorParams& ip = mission_.integrator;
  auto check = [](int flag, const char* what) {
    if (flag < 0) throw std::invalid_argument(std::string("CVODE set-up failed: ") + what);
  };
  check(SUNContext_Create(nullptr, &cv_->ctx), "SUNContext_Create");
  cv_->y = N_VNew_Serial(kNumStates, cv_->ctx);
  std::copy(x_.begin(), x_.end(), N_VGetArrayPointer(cv_->y));
  const bool adams = ip.method == "adams";
  cv_->mem = CVodeCreate(adams ? CV_ADAMS : CV_BDF, cv_->ctx);
  if (cv_->mem == nullptr) throw std::invalid_argument("CVodeCreate failed");
  check(CVodeSetErrHandlerFn(cv_->mem, CvodeCallbacks::SilentErrors, nullptr), "err handler");
  check(CVodeInit(cv_->mem, CvodeCallbacks::Rhs, 0.0, cv_->y), "CVodeInit");
  check(CVodeSStolerances(cv_->mem, ip.rel_tol, ip.abs_tol), "tolerances");
  check(CVodeSetUserData(cv_->mem, this), "user data");
  if (adams) {
    // Non-stiff model: Adams + fixed point is ~3x cheaper than BDF + Newton (ENGINEERING_NOTES).
    cv_->nls = SUNNonlinSol_FixedPoint(cv_->y, 0, cv_->ctx);
    check(CVodeSetNonlinearSolver(cv_->mem, cv_->nls), "fixed-point solver");
  } else {
    cv_->A = SUNDenseMatrix(kNumStates, kNumStates, cv_->ctx);
    cv_->ls = SUNLinSol_Dense(cv_->y, cv_->A, cv_->ctx);
    check(CVodeSetLinearSolver(cv_->mem, cv_->ls, cv_->A), "dense linear solver");
  }
  check(CVodeSetMaxNumSteps(cv_->mem, ip.max_num_steps), "max steps");
  const double period_s = 1.0 / mission_.header.gnc_rate_hz;
  check(CVodeSetMaxStep(cv_->mem, ip.max_step_s > 0.0 ? ip.max_step_s : period_s), "max step");
  if (ip.max_order > 0) check(CVodeSetMaxOrd(cv_->mem, ip.max_order), "max order");
  check(CVodeSetMaxNonlinIters(cv_->mem, ip.max_nonlin_iters), "max nonlinear iterations");
  check(CVodeSetNonlinConvCoef(cv_->mem, ip.nonlin_conv_coef), "nonlinear convergence coefficient");
  check(CVodeRootInit(cv_->mem, 1, CvodeCallbacks::Root), "root init");
  check(CVodeSetNoInactiveRootWarn(cv_->mem), "inactive root warning");
  input_ = MakeInput();
  ReInit(0.0);
}

void VehicleSimulator::HarvestCvodeCounters() {
  long nfe = 0, nst = 0, netf = 0;
  CVodeGetNumRhsEvals(cv_->mem, &nfe);
  CVodeGetNumSteps(cv_->mem, &nst);
  CVodeGetNumErrTestFails(cv_->mem, &netf);
  counters_.rhs_evals += nfe - cv_->last_nfe;
  counters_.cvode_steps += nst - cv_->last_nst;
  counters_.error_test_failures += netf - cv_->last_netf;
  cv_->last_nfe = nfe;
  cv_->last_nst = nst;
  cv_->last_netf = netf;
}

void VehicleSimulator::ReInit(double t_s) {
  HarvestCvodeCounters();
  // Start from the last accepted step size: skips CVODE's initial-step estimation (RHS evals).
  sunrealtype h_last = 0.0;
  if (mission_.integrator.init_step_from_last && cv_->last_nst > 0 && CVodeGetLastStep(cv_->mem, &h_last) == CV_SUCCESS && h_last > 0.0) {
    cv_->h_init = h_last;
  }
  CVodeSetInitStep(cv_->mem, cv_->h_init);
  std::copy(x_.begin(), x_.end(), N_VGetArrayPointer(cv_->y));
  CVodeReInit(cv_->mem, t_s, cv_->y);  // resets CVODE's counters
  cv_->last_nfe = cv_->last_nst = cv_->last_netf = 0;
  int dir = on_ground_ ? 1 : -1;
  CVodeSetRootDirection(cv_->mem, &dir);
  ++counters_.reinits;
  need_reinit_ = false;
}

ModelInput VehicleSimulator::MakeInput() const {
  ModelInput in;
  switch (engine_mode_) {
    case EngineMode::kOff: in.thrust_target = ThrustTarget::kHold; break;
    case EngineMode::kStarting: in.thrust_target = ThrustTarget::kIdle; break;
    case EngineMode::kRunning: in.thrust_target = ThrustTarget::kCommand; break;
    case EngineMode::kShutdown:
    case EngineMode::kFailed: in.thrust_target = ThrustTarget::kZero; break;
  }
  // The command is produced thrust within the reported range (efficiency x gross range): the engine
  // is asked for the gross thrust that produces it at the reported efficiency.
  in.thrust_cmd_gross_N = cmd_.thrust_cmd_N / efficiency_;
  in.thrust_min_N = thrust_min_avail_N_;
  in.thrust_max_N = thrust_max_avail_N_;
  in.thrust_rate_max_Nps = thrust_rate_avail_Nps_;
  in.efficiency = efficiency_;
  in.vane_cmd_rad[0] = cmd_.vane_pitch_rad;
  in.vane_cmd_rad[1] = cmd_.vane_yaw_rad;
  in.vane_cmd_rad[2] = cmd_.vane_roll_rad;
  in.vane_max_rad = vane_max_avail_rad_;
  in.wind_I_mps = wind_I_mps_;
  in.on_ground = on_ground_;
  in.fuel_empty = x_[kMass] <= model_.mass_dry_kg;
  return in;
}

void VehicleSimulator::EngineBoundary(TimeNs t_ns) {
  if (engine_mode_ == EngineMode::kStarting &&
      t_ns >= engine_start_ns_ + SecondsToNs(vehicle_.engine.startup_time_s)) {
    engine_mode_ = EngineMode::kRunning;
  }
  if (engine_mode_ == EngineMode::kShutdown && x_[kThrustGross] < 0.5) {
    engine_mode_ = EngineMode::kOff;
    x_[kThrustGross] = 0.0;
    need_reinit_ = true;
  }
  if (x_[kMass] <= model_.mass_dry_kg) {
    if (x_[kMass] < model_.mass_dry_kg) need_reinit_ = true;
    x_[kMass] = model_.mass_dry_kg;  // overshoot of at most alpha T dt
    if (engine_mode_ == EngineMode::kRunning || engine_mode_ == EngineMode::kStarting) {
      engine_mode_ = EngineMode::kFailed;  // flame-out: fuel exhausted
    }
  }
}

void VehicleSimulator::ApplyFaults(TimeNs t_ns) {
  std::optional<FaultType> propulsion;  // the first propulsion fault of this call
  while (next_fault_ < mission_.faults.size() &&
         SecondsToNs(mission_.faults[next_fault_].t_s) <= t_ns) {
    const FaultParams& f = mission_.faults[next_fault_++];
    switch (f.type) {
      case FaultType::kThrustRange:
        thrust_min_avail_N_ = f.thrust_min_N;
        thrust_max_avail_N_ = f.thrust_max_N;
        break;
      case FaultType::kVaneRange:
        vane_max_avail_rad_ = f.vane_max_rad;
        // The new limit is a mechanical stop: deflections beyond it are cut at once.
        for (int i = kVanePitch; i <= kVaneRoll; ++i) {
          x_[i] = std::clamp(x_[i], -vane_max_avail_rad_, vane_max_avail_rad_);
        }
        break;
      case FaultType::kThrustEfficiency:
        efficiency_ = f.efficiency;
        break;
      case FaultType::kEngineOut: {
        // One of k running engines stops at once: range, spool rate and (through T_g) fuel flow of
        // the lumped engine scale by (k-1)/k; the thrust line stays on the axis (docs).
        const double k = engines_running_;
        auto keep = [k](double x) { return x * (k - 1.0) / k; };  // 2700 N -> 1800 N exactly
        --engines_running_;
        thrust_min_avail_N_ = keep(thrust_min_avail_N_);
        thrust_max_avail_N_ = keep(thrust_max_avail_N_);
        thrust_rate_avail_Nps_ = keep(thrust_rate_avail_Nps_);
        x_[kThrustGross] = keep(x_[kThrustGross]);
        break;
      }
    }
    ++counters_.faults_applied;
    need_reinit_ = true;
    if (!propulsion && f.type != FaultType::kVaneRange) propulsion = f.type;
  }
  // The braking bound's input: the first propulsion fault in flight (a fault on the ground or after the
  // touchdown leaves nothing to brake).
  if (propulsion && !propulsion_fault_ && !on_ground_ && !touchdown_) {
    propulsion_fault_ = PropulsionFaultState{NsToSeconds(t_ns), *propulsion, x_, MakeInput()};
  }
}

TimeNs VehicleSimulator::NextEventNs(TimeNs after_ns, TimeNs until_ns) const {
  TimeNs t = until_ns;
  if (next_fault_ < mission_.faults.size()) {
    const TimeNs tf = SecondsToNs(mission_.faults[next_fault_].t_s);
    if (tf > after_ns) t = std::min(t, tf);
  }
  if (engine_mode_ == EngineMode::kStarting) {
    const TimeNs te = engine_start_ns_ + SecondsToNs(vehicle_.engine.startup_time_s);
    if (te > after_ns) t = std::min(t, te);
  }
  return t;
}

void VehicleSimulator::RecordTouchdown(double t_s) {
  ++counters_.touchdowns;
  if (touchdown_) return;  // keep the first touchdown of the flight
  TouchdownRecord td;
  td.t_s = t_s;
  td.t_ns = SecondsToNs(t_s);
  td.r_I_m = Vec3(x_[kPos], x_[kPos + 1], x_[kPos + 2]);
  td.v_I_mps = Vec3(x_[kVel], x_[kVel + 1], x_[kVel + 2]);
  td.vertical_speed_mps = x_[kVel];
  const Quat q(x_[kQuat], x_[kQuat + 1], x_[kQuat + 2], x_[kQuat + 3]);
  td.tilt_rad = TiltAngle(q.normalized());
  td.rate_norm_radps = Vec3(x_[kRate], x_[kRate + 1], x_[kRate + 2]).norm();
  td.mass_kg = x_[kMass];
  td.fuel_used_kg = mass_initial_kg_ - x_[kMass];
  const PadParams* pad = mission_.header.FindPad(mission_.touchdown_pad);
  if (pad == nullptr) pad = &mission_.header.pads[0];
  td.pad_name = pad->name;
  td.pad_error_I_m = td.r_I_m - pad->r_I_m;
  td.position_error_m = std::hypot(td.pad_error_I_m[1], td.pad_error_I_m[2]);
  touchdown_ = td;
}

void VehicleSimulator::HandleRoot(double t_s) {
  ++counters_.root_events;
  if (!on_ground_) {
    // A contact before the first climb above the arm height is a bounce at lift-off (thrust margin
    // crossing zero, e.g. in wind), not the flight's touchdown: counted, not recorded.
    if (touchdown_armed_) {
      RecordTouchdown(t_s);
    } else {
      ++counters_.liftoff_bounces;
    }
    // Rest on the ground from now on: no sinking, no sliding, no rotation (attitude kept).
    x_[kPos] = 0.0;
    for (int i = 0; i < 3; ++i) x_[kVel + i] = x_[kRate + i] = 0.0;
    on_ground_ = true;
  } else {
    on_ground_ = false;
    ++counters_.liftoffs;
  }
  need_reinit_ = true;
}

void VehicleSimulator::LiftoffIfThrustExceedsWeight() {
  if (!on_ground_) return;
  const ModelInput in = MakeInput();
  if (LiftoffMargin(x_.data(), in, model_) > 0.0) {
    on_ground_ = false;
    ++counters_.liftoffs;
    need_reinit_ = true;
  }
}

void VehicleSimulator::Rk4(double t0_s, double t1_s) {
  const int n = std::max(1, static_cast<int>(std::ceil((t1_s - t0_s) / 1e-3)));
  const double h = (t1_s - t0_s) / n;
  StateVector k1, k2, k3, k4, tmp;
  for (int s = 0; s < n; ++s) {
    Derivatives(x_.data(), input_, model_, k1.data());
    for (int i = 0; i < kNumStates; ++i) tmp[i] = x_[i] + 0.5 * h * k1[i];
    Derivatives(tmp.data(), input_, model_, k2.data());
    for (int i = 0; i < kNumStates; ++i) tmp[i] = x_[i] + 0.5 * h * k2[i];
    Derivatives(tmp.data(), input_, model_, k3.data());
    for (int i = 0; i < kNumStates; ++i) tmp[i] = x_[i] + h * k3[i];
    Derivatives(tmp.data(), input_, model_, k4.data());
    for (int i = 0; i < kNumStates; ++i) {
      x_[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    ++counters_.rk4_fallback_steps;
  }
  if (!on_ground_ && x_[kPos] < 0.0) HandleRoot(t1_s);  // touchdown within the fallback segment
  need_reinit_ = true;
}

StepStatus VehicleSimulator::Advance(TimeNs t_next_ns, const msg::ActuatorCommand& cmd) {
  if (t_next_ns <= now_ns_) {
    ++counters_.invalid_times;
    return StepStatus::kInvalidTime;
  }
  StepStatus status = StepStatus::kOk;
  msg::EngineRequest request = cmd.engine;
  if (Finite(cmd)) {
    cmd_ = cmd;
  } else {
    ++counters_.invalid_commands;
    status = StepStatus::kInvalidCommand;
    request = msg::EngineRequest::kNone;
  }
  ++counters_.advances;
  // Engine requests, scheduled events and the wind are evaluated at the step boundary.
  if (request == msg::EngineRequest::kStart && engine_mode_ == EngineMode::kOff &&
      x_[kMass] > model_.mass_dry_kg) {
    engine_mode_ = EngineMode::kStarting;
    engine_start_ns_ = now_ns_;
  } else if (request == msg::EngineRequest::kShutdown &&
             (engine_mode_ == EngineMode::kStarting || engine_mode_ == EngineMode::kRunning)) {
    engine_mode_ = EngineMode::kShutdown;
  }
  EngineBoundary(now_ns_);
  ApplyFaults(now_ns_);
  wind_I_mps_ = wind_.Step(now_ns_, t_next_ns - now_ns_, std::max(x_[kPos], 0.0),
                           Vec3(x_[kVel], x_[kVel + 1], x_[kVel + 2]));

  TimeNs seg_start_ns = now_ns_;
  while (seg_start_ns < t_next_ns) {
    const TimeNs seg_end_ns = NextEventNs(seg_start_ns, t_next_ns);
    const double seg_end_s = NsToSeconds(seg_end_ns);
    double t_s = NsToSeconds(seg_start_ns);
    LiftoffIfThrustExceedsWeight();
    const ModelInput in = MakeInput();
    // Reinitialise where the input changes: integrating through the jump (Adams history built
    // with the old input) gave errors of O(h * jump) that did not shrink with the tolerance.
    if (need_reinit_ || !(in == input_)) {
      input_ = in;
      ReInit(t_s);
    } else {
      ++counters_.reinits_skipped;
    }
    for (;;) {
      CVodeSetStopTime(cv_->mem, seg_end_s);
      sunrealtype t_ret = t_s;
      const int flag = CVode(cv_->mem, seg_end_s, cv_->y, &t_ret, CV_NORMAL);
      HarvestCvodeCounters();
      if (flag == CV_ROOT_RETURN) {
        const double* y = N_VGetArrayPointer(cv_->y);
        std::copy(y, y + kNumStates, x_.begin());
        HandleRoot(t_ret);
        t_s = t_ret;
        input_ = MakeInput();
        ReInit(t_s);
        continue;
      }
      if (flag >= 0) {
        const double* y = N_VGetArrayPointer(cv_->y);
        std::copy(y, y + kNumStates, x_.begin());
        if (x_[kPos] > kTouchdownArmHeight_m) touchdown_armed_ = true;
        // A lift-off at r_up = 0 with barely more thrust than weight starts the touchdown root at
        // g = 0, where CVODE cannot see the crossing: never let the vehicle sink through the ground.
        if (!on_ground_ && x_[kPos] < 0.0) {
          ++counters_.missed_touchdowns;
          HandleRoot(seg_end_s);
        }
        break;
      }
      // Integration failure: never abort; finish the segment with fixed-step RK4 from the last
      // good state (x_ still holds it) and reinitialise next time.
      ++counters_.integration_failures;
      status = StepStatus::kIntegratorRecovered;
      Rk4(t_s, seg_end_s);
      if (x_[kPos] > kTouchdownArmHeight_m) touchdown_armed_ = true;
      break;
    }
    seg_start_ns = seg_end_ns;
    now_ns_ = seg_end_ns;
    ApplyFaults(now_ns_);
    EngineBoundary(now_ns_);
  }
  now_ns_ = t_next_ns;
  UpdateTruth();
  return status;
}

void VehicleSimulator::UpdateTruth() {
  const ModelInput in = MakeInput();
  StateVector xd{};
  ModelForces f;
  Derivatives(x_.data(), in, model_, xd.data(), &f);
  TruthState& t = truth_;
  t.t_ns = now_ns_;
  t.mass_kg = x_[kMass];
  t.r_I_m = Vec3(x_[kPos], x_[kPos + 1], x_[kPos + 2]);
  t.v_I_mps = Vec3(x_[kVel], x_[kVel + 1], x_[kVel + 2]);
  t.q_BI = Quat(x_[kQuat], x_[kQuat + 1], x_[kQuat + 2], x_[kQuat + 3]);
  t.w_B_radps = Vec3(x_[kRate], x_[kRate + 1], x_[kRate + 2]);
  t.thrust_gross_N = x_[kThrustGross];
  t.thrust_N = f.thrust_N;
  for (int i = 0; i < 3; ++i) {
    t.vane_rad[i] = std::clamp(x_[kVanePitch + i], -vane_max_avail_rad_, vane_max_avail_rad_);
  }
  t.wind_I_mps = wind_I_mps_;
  t.thrust_B_N = f.thrust_B_N;
  t.aero_B_N = f.aero_B_N;
  t.moment_B_Nm = f.moment_B_Nm;
  t.density_kgpm3 = f.density_kgpm3;
  t.tilt_rad = TiltAngle(t.q_BI.normalized());
  switch (engine_mode_) {
    case EngineMode::kOff:
    case EngineMode::kShutdown: t.engine_state = msg::EngineState::kOff; break;
    case EngineMode::kStarting: t.engine_state = msg::EngineState::kStarting; break;
    case EngineMode::kRunning: t.engine_state = msg::EngineState::kRunning; break;
    case EngineMode::kFailed: t.engine_state = msg::EngineState::kFailed; break;
  }
  t.on_ground = on_ground_;
  t.thrust_min_avail_N = thrust_min_avail_N_;
  t.thrust_max_avail_N = thrust_max_avail_N_;
  t.vane_max_avail_rad = vane_max_avail_rad_;
  t.efficiency = model_.thrust_efficiency * efficiency_;
  t.engines_running = engines_running_;
  t.fuel_used_kg = mass_initial_kg_ - x_[kMass];
}

msg::SensorFrame VehicleSimulator::Sense() {
  const SensorParams& s = mission_.sensors;
  const double k = mission_.dispersions.sensor_noise_scale;
  const double kb = mission_.dispersions.sensor_bias_scale;
  auto noise3 = [&](double sigma) -> Vec3 {
    const double a = normal_(sensor_rng_), b = normal_(sensor_rng_), c = normal_(sensor_rng_);
    return Vec3(a, b, c) * (k * sigma);
  };
  // Fixed draw order (14 normals per frame) keeps frames bit-identical for a given seed.
  const Vec3 r = truth_.r_I_m + kb * s.position_bias_m + noise3(s.position_noise_m);
  const Vec3 v = truth_.v_I_mps + kb * s.velocity_bias_mps + noise3(s.velocity_noise_mps);
  const Vec3 dtheta_B = kb * s.attitude_bias_rad + noise3(s.attitude_noise_rad);
  const Quat q = QuatMultiply(truth_.q_BI.normalized(), SmallRotation(dtheta_B));
  const Vec3 w = truth_.w_B_radps + kb * s.rate_bias_radps + noise3(s.rate_noise_radps);
  const double m =
      truth_.mass_kg + kb * s.mass_bias_kg + k * s.mass_noise_kg * normal_(sensor_rng_);
  // Measured thrust: what the engine produces (truth, dispersion included), before the vane loss.
  const double thrust_engine = truth_.efficiency * truth_.thrust_gross_N;
  const double thrust =
      thrust_engine + kb * s.thrust_bias_N + k * s.thrust_noise_N * normal_(sensor_rng_);

  msg::SensorFrame f;
  f.t_ns = now_ns_;
  for (int i = 0; i < 3; ++i) {
    f.r_I_m[i] = r[i];
    f.v_I_mps[i] = v[i];
    f.w_B_radps[i] = w[i];
  }
  for (int i = 0; i < 4; ++i) f.q_BI[i] = q[i];
  f.mass_kg = m;
  f.thrust_N = thrust;
  f.thrust_min_N = efficiency_ * thrust_min_avail_N_;
  f.thrust_max_N = efficiency_ * thrust_max_avail_N_;
  f.vane_max_rad = vane_max_avail_rad_;
  f.engine_state = truth_.engine_state;
  f.on_ground = on_ground_ ? 1 : 0;
  f.touchdown = touchdown_ ? 1 : 0;
  f.step = static_cast<std::uint32_t>(counters_.advances);
  return f;
}

}  // namespace fsvf::vsim
