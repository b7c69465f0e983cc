# Figure 9b of the reference: the 9a mission, retargeted in descent to [Up, East, North] = [0, -40, -40]
# by a command at 25 s mission time (the descent begins at ~19 s): a retarget plan to the new pad.
name: fig9b_retarget
description: Figure 9a mission with a new landing target [0, -40, -40] commanded at 25 s (in descent)
expected_outcome: lands on the new pad (retarget) within 1 m at 0.5 +/- 0.1 m/s, upright, with a retarget plan applied
vehicle: ../vehicles/dtv_single.yaml
duration_s: 120.0
seed: 2
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
  - {name: landing, r_I_m: [0.0, -100.0, 50.0]}
  - {name: retarget, r_I_m: [0.0, -40.0, -40.0]}
touchdown_pad: retarget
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
  targets:
    takeoff_pad: takeoff
    ascent: {r_I_m: [100.0, 0.0, 0.0], v_I_mps: [0.0, 0.0, 0.0]}
    landing_pad: landing
    abort_pads: [{pad: takeoff}]
    retargets: [{t_s: 25.0, pad: retarget}]
  guidance:
    deadline_s: 30.0   # FES/lockstep: far above any solve time (the FES also overrides it, docs/missions.md)
    v_max_mps: 6.0     # a speed the position loop (1 rad/s) tracks within the replan thresholds
    tilt_max_deg: 15.0 # plan inside the controller's 25 deg cone: margin for feedback
    tf_min_s: 5.0
    tf_max_s: 90.0
    lambda1: 1.0e-3     # thrust-rate weight (default 1e-4): smoother plans the spool lag can follow
pass_criteria:
  expect: landing
  landing_pad: retarget
  landing_error_max_m: 1.0
  touchdown_vz_mps: 0.5
  touchdown_vz_tol_mps: 0.1
  tilt_max_deg: 5.0
  rate_norm_max_dps: 10.0
  min_plans_applied: 3
  required_plan_reasons: [first_plan, phase_change, retarget]
