# Defect 5 of issue 10 (docs/control.md, disturbance observer): a steady 10 m/s wind from the North-East
# with Dryden turbulence over the whole flight, single-engine DTV. Climb to 60 m, land on a pad 80 m
# away. Before the observer the position loop settled downwind by (drag / m k_r) and landed ~1 m off.
name: wind_ne_single
description: 10 m/s steady wind from the North-East with Dryden turbulence (10 m/s at 20 ft), climb to 60 m, pad 80 m away
expected_outcome: lands on the landing pad within 1 m (0.3 m with the disturbance observer) at 0.5 +/- 0.1 m/s, upright
vehicle: ../vehicles/dtv_single.yaml
duration_s: 120.0
seed: 25
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
  - {name: landing, r_I_m: [0.0, 40.0, -69.282]}
environment:
  gravity_mps2: 9.80665
  wind:
    steady_I_mps: [0.0, -7.07107, -7.07107]
    turbulence: {wind_speed_20ft_mps: 10.0}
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
