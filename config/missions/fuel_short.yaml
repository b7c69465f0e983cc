# Fuel-short landing target: the vehicle starts with 0.9 kg of fuel (52.9 kg, dry 52 kg) and is sent to
# a pad 340 m West. After start-up, takeoff and the ascent to 30 m ~0.55 kg are left, of which the plans
# keep 0.245 kg for the vertical landing (target manager reserve): not enough to fly 340 m (the
# reachability bound makes the guidance solve the min-landing-error variant, eq. 32). The min-error
# plans fly as far towards the pad as the fuel allows (they climb to ~74 m and glide); landing guidance
# then only nulls the lateral velocity and lands vertically where the vehicle is.
# Expected bound: the min-error plans predict a miss of 3 m (at the phase change) to 16 m (last replan,
# after tracking losses); touchdown within 25 m of the pad = that prediction plus margin. A flight that
# wasted its fuel or gave up the pad would miss by up to 340 m; with 0.3 kg more it reaches the pad.
name: fuel_short
description: Pad 340 m away with 0.9 kg of fuel, min-landing-error guidance
expected_outcome: min-error guidance used, touchdown within 25 m of the unreachable pad, upright at 0.5 +/- 0.1 m/s
vehicle: ../vehicles/dtv_single.yaml
duration_s: 150.0
seed: 7
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
  - {name: far, r_I_m: [0.0, -340.0, 0.0]}
touchdown_pad: far
initial: {mass_kg: 52.9}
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
    ascent: {r_I_m: [30.0, 0.0, 0.0], v_I_mps: [0.0, 0.0, 0.0]}
    landing_pad: far
    abort_pads: [{pad: takeoff}]
  guidance:
    deadline_s: 30.0   # FES/lockstep: far above any solve time (the FES also overrides it, docs/missions.md)
    v_max_mps: 6.0
    tilt_max_deg: 15.0
    tf_min_s: 5.0
    tf_max_s: 90.0
pass_criteria:
  expect: min_error_landing
  landing_pad: far
  landing_error_max_m: 25.0
  touchdown_vz_mps: 0.5
  touchdown_vz_tol_mps: 0.1
  tilt_max_deg: 5.0
  rate_norm_max_dps: 10.0
  min_plans_applied: 2
