# Issue 10 envelope: a 15 m/s gust towards East at 3 -> 2 m height in the landing descent (single-engine DTV).
# Without wind the vehicle passes 3 m at 30.8 s and 2 m one second later (0.5 m/s descent);
# the gust blows from 30.8 s for 2 s (1-cos ramps of 0.3 s). It must still land within the criteria
# (touchdown speed included): the disturbance observer cancels the drag the gust adds.
name: wind_gust_landing_single
description: 15 m/s gust towards East at 2-3 m height during the landing, climb to 60 m, pad 80 m away
expected_outcome: lands on the landing pad within 1 m at 0.5 +/- 0.1 m/s, upright, despite the gust in the last metres
vehicle: ../vehicles/dtv_single.yaml
duration_s: 120.0
seed: 27
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
  - {name: landing, r_I_m: [0.0, 40.0, -69.282]}
environment:
  gravity_mps2: 9.80665
  wind:
    steady_I_mps: [0.0, 0.0, 0.0]
    gusts:
      - {start_s: 30.8, duration_s: 2.0, speed_mps: 15.0, towards_I: [0.0, 1.0, 0.0],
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
    ascent: {r_I_m: [60.0, 0.0, 0.0], v_I_mps: [0.0, 0.0, 0.0]}
    landing_pad: landing
    abort_pads: [{pad: takeoff}]
  guidance:
    deadline_s: 30.0   # FES/lockstep: far above any solve time (the FES also overrides it, docs/missions.md)
    v_max_mps: 6.0
    tilt_max_deg: 15.0
    tf_min_s: 5.0
    tf_max_s: 90.0
    lambda1: 1.0e-3
pass_criteria:
  expect: landing
  landing_pad: landing
  landing_error_max_m: 1.0
  touchdown_vz_mps: 0.5
  touchdown_vz_tol_mps: 0.1
  tilt_max_deg: 5.0
  rate_norm_max_dps: 10.0
