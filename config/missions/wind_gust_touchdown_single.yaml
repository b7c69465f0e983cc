# Issue 13: a 15 m/s gust towards East at 1.2 m height in the landing descent (single-engine DTV)
# in a 7 m/s steady East wind with Dryden turbulence (W20 = 5 m/s): the case of the robust campaign
# rows that failed at touchdown (gusts at 0.9-2.2 m height that still blow in the last 0.2-1 m). The
# vehicle passes 1.2 m at 34.4 s; the gust blows from 34.4 s for 2 s (1-cos ramps of 0.3 s), i.e.
# down to ~0.2 m without the gate. Without the touchdown gate (flight_sw.control.touchdown_gate,
# docs/control.md) it touches down drifting and righting itself: 1.92 m off, 20.9 deg/s (fail); with
# it the descent stops while the vehicle is pushed and resumes when it has recovered: 0.010 m.
# ctest mission:wind_gust_touchdown_single flies it, and :gate_off expects the fail with the gate off.
name: wind_gust_touchdown_single
description: 15 m/s gust towards East at 1.2 m height in a 7 m/s wind during the landing, climb to 60 m, pad 80 m away
expected_outcome: lands on the landing pad within 1 m at 0.5 +/- 0.1 m/s, upright, after holding its height while the gust blows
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
    steady_I_mps: [0.0, 7.0, 0.0]
    turbulence: {wind_speed_20ft_mps: 5.0}
    gusts:
      - {start_s: 34.4, duration_s: 2.0, speed_mps: 15.0, towards_I: [0.0, 1.0, 0.0],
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
  control:
    touchdown_gate: {enabled: true}   # the default; here so that the ctest can turn it off by --set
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
