# No trajectory during warm-up: every solve counts as failed from 0 s, so no first plan is ever
# flyable (the first plan and its retries fail); after startup_timeout_s the vehicle goes to idle and
# never takes off, then shuts down after idle_time_s.
name: no_trajectory
description: "Forced solver failure from 0 s, no flyable first trajectory during the engine warm-up"
expected_outcome: never leaves the ground; mode 0 -> 4 (idle) at the startup timeout, then engine off
vehicle: ../vehicles/dtv_single.yaml
duration_s: 40.0
seed: 6
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
  - {name: landing, r_I_m: [0.0, -100.0, 50.0]}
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
  inject_solver_failure_at_s: 0.0
  targets:
    takeoff_pad: takeoff
    ascent: {r_I_m: [100.0, 0.0, 0.0], v_I_mps: [0.0, 0.0, 0.0]}
    landing_pad: landing
    abort_pads: [{pad: takeoff}]
  guidance:
    deadline_s: 30.0   # FES/lockstep: far above any solve time (the FES also overrides it, docs/missions.md)
    v_max_mps: 6.0     # a speed the position loop (1 rad/s) tracks within the replan thresholds
    tilt_max_deg: 15.0 # plan inside the controller's 25 deg cone: margin for feedback
    tf_min_s: 5.0
    tf_max_s: 90.0
    lambda1: 1.0e-3     # thrust-rate weight (default 1e-4): smoother plans the spool lag can follow
pass_criteria:
  expect: no_takeoff
  landing_pad: takeoff
  ground_altitude_max_m: 0.05
