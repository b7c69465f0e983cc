# Figure 9d of the reference: the 9a mission with a 14 m/s gust towards the West during the ascent.
# Liftoff is at 6.98 s (start command 1 s, 5 s engine start, spool-up); the gust blows from 9 s (2 s after liftoff)
# for 2 s (1-cos ramps of 0.3 s). It pushes the vehicle off the ascent plan beyond the tracking
# thresholds: one or more corrective (tracking_error) trajectories are computed; the landing is nominal.
name: fig9d_wind_gust
description: Figure 9a mission with a 14 m/s westward gust from 9 s for 2 s (during the ascent)
expected_outcome: tracking-error replans after the gust, then lands on the landing pad within 1 m at 0.5 +/- 0.1 m/s, upright
vehicle: ../vehicles/dtv_single.yaml
duration_s: 120.0
seed: 4
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
  - {name: landing, r_I_m: [0.0, -100.0, 50.0]}
environment:
  gravity_mps2: 9.80665
  wind:
    steady_I_mps: [0.0, 0.0, 0.0]
    gusts:
      - {start_s: 9.0, duration_s: 2.0, speed_mps: 14.0, towards_I: [0.0, -1.0, 0.0],
         shape: one_minus_cos, ramp_s: 0.3}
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
  replan:
    tracking_error_r_m: 2.0    # tighter than the default 3 m: nominal flights stay below 0.9 m / 1.2 m/s
    tracking_error_v_mps: 1.5
  guidance:
    deadline_s: 30.0   # FES/lockstep: far above any solve time (the FES also overrides it, docs/missions.md)
    v_max_mps: 6.0     # a speed the position loop (1 rad/s) tracks within the replan thresholds
    tilt_max_deg: 15.0 # plan inside the controller's 25 deg cone: margin for feedback
    tf_min_s: 5.0
    tf_max_s: 90.0
    lambda1: 1.0e-3     # thrust-rate weight (default 1e-4): smoother plans the spool lag can follow
pass_criteria:
  expect: landing
  landing_pad: landing
  landing_error_max_m: 1.0
  touchdown_vz_mps: 0.5
  touchdown_vz_tol_mps: 0.1
  tilt_max_deg: 5.0
  rate_norm_max_dps: 10.0
  min_plans_applied: 3
  required_plan_reasons: [first_plan, tracking_error, phase_change]
