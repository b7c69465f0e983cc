# Forced solver failure in mode 2: from 16 s (in the ascent towards [60, -30, -30]) every solve counts
# as failed and solver_failure is raised: emergency landing at the horizontally closest abort pad
# (abort_west at [0, -40, -40], ~21 m away at 16 s, against ~35 m for the takeoff pad), no more plans.
name: solver_failure
description: Ascent towards [60, -30, -30], forced solver failure at 16 s, emergency landing at the closest abort pad
expected_outcome: emergency landing on abort_west within 1 m at 0.5 +/- 0.1 m/s, upright
vehicle: ../vehicles/dtv_single.yaml
duration_s: 150.0
seed: 5
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
  - {name: landing, r_I_m: [0.0, -100.0, 50.0]}
  - {name: abort_west, r_I_m: [0.0, -40.0, -40.0]}
touchdown_pad: abort_west
environment:
  gravity_mps2: 9.80665
  wind: {steady_I_mps: [0.0, 0.0, 0.0]}
sensors:
  position_noise_m: 0.02
  velocity_noise_mps: 0.01
  attitude_noise_deg: 0.05
  rate_noise_degps: 0.05
  mass_noise_kg: 0.02
  thrust_noise_N: 1.0
flight_sw:
  engine_start_time_s: 1.0
  startup_timeout_s: 10.0
  idle_time_s: 3.0
  inject_solver_failure_at_s: 16.0
  targets:
    takeoff_pad: takeoff
    ascent: {r_I_m: [60.0, -30.0, -30.0], v_I_mps: [0.0, 0.0, 0.0]}
    landing_pad: landing
    abort_pads: [{pad: takeoff}, {pad: abort_west}]
  guidance:
    deadline_s: 30.0   # FES/lockstep: far above any solve time (the FES also overrides it, docs/missions.md)
    v_max_mps: 6.0     # a speed the position loop (1 rad/s) tracks within the replan thresholds
    tilt_max_deg: 15.0 # plan inside the controller's 25 deg cone: margin for feedback
    tf_min_s: 5.0
    tf_max_s: 90.0
    lambda1: 1.0e-3     # thrust-rate weight (default 1e-4): smoother plans the spool lag can follow
pass_criteria:
  expect: emergency_landing
  landing_pad: abort_west
  landing_error_max_m: 1.0
  touchdown_vz_mps: 0.5
  touchdown_vz_tol_mps: 0.1
  tilt_max_deg: 5.0
  rate_norm_max_dps: 10.0
  min_plans_applied: 1
  required_plan_reasons: [first_plan]
