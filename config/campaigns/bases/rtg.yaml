# Campaign base, class RTG: the 3D base with a retarget command (time and pad set by the campaign).
# The campaign (config/campaigns/test_plan.yaml) sets the climb altitude, the dispersions, wind,
# gusts and faults through --set overrides; this file alone is 1d_nominal with empty dispersions.
name: campaign_rtg
description: Campaign base RTG (3D mission with a retarget command to a second pad)
expected_outcome: lands on the retarget pad within 1 m at 0.5 +/- 0.1 m/s, upright, with a retarget plan
vehicle: ../../vehicles/dtv_single.yaml
duration_s: 180.0
seed: 1
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
  - {name: landing, r_I_m: [0.0, -100.0, 50.0]}
  - {name: retarget, r_I_m: [0.0, -40.0, -40.0]}
  - {name: abort, r_I_m: [0.0, 0.0, -30.0]}
initial: {r_I_m: [0.0, 0.0, 0.0]}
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
dispersions: {drag_scale: 1.0}
flight_sw:
  engine_start_time_s: 1.0
  startup_timeout_s: 10.0
  idle_time_s: 3.0
  targets:
    takeoff_pad: takeoff
    ascent: {r_I_m: [30.0, 0.0, 0.0], v_I_mps: [0.0, 0.0, 0.0]}
    landing_pad: landing
    abort_pads: [{pad: takeoff}, {pad: abort}]
    retargets: [{t_s: 25.0, pad: retarget}]
  guidance:
    deadline_s: 30.0   # FES/lockstep: far above any solve time (the FES also overrides it)
    v_max_mps: 6.0
    tilt_max_deg: 15.0
    descent_thrust_reserve: 0.35  # descent plans keep 35 % of T_max until a fault (the triple's engine-out
                                  # third) if that leaves 1.1 m g; the single cannot and keeps none (docs/guidance.md)
    tf_min_s: 5.0
    tf_max_s: 90.0
    lambda1: 1.0e-3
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
