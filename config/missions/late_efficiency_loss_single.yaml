# An efficiency loss (0.873, T/W 1.3) 2 s before the end of a fast min-fuel descent (issue 13,
# campaign row 1D-fault-single-0094 without its dispersions): less than replan.min_remaining_s of
# plan is left, so no replan comes, and the plan was made for full thrust. The flight software hands
# the descent to landing guidance's braking profile at once (docs/flight_sw.md, "Braking
# hand-over"). Before that rule the vehicle followed the old plan into an emergency landing.
name: late_efficiency_loss_single
description: Efficiency loss 2 s before the end of the descent plan, braked by landing guidance (1D, single engine)
expected_outcome: lands back on the takeoff pad within 1 m at 0.5 +/- 0.1 m/s, upright
vehicle: ../vehicles/dtv_single.yaml
duration_s: 180.0
seed: 1
gnc_rate_hz: 100
integrator: {method: adams, rel_tol: 1.0e-6, abs_tol: 1.0e-6}
pads:
  - {name: takeoff, r_I_m: [0.0, 0.0, 0.0]}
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
faults:
  - {type: thrust_efficiency, t_s: 24.3, efficiency: 0.873}
flight_sw:
  engine_start_time_s: 1.0
  startup_timeout_s: 10.0
  idle_time_s: 3.0
  targets:
    takeoff_pad: takeoff
    ascent: {r_I_m: [80.0, 0.0, 0.0], v_I_mps: [0.0, 0.0, 0.0]}
    landing_pad: takeoff
    abort_pads: [{pad: takeoff}, {pad: abort}]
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
  landing_pad: takeoff
  landing_error_max_m: 1.0
  touchdown_vz_mps: 0.5
  touchdown_vz_tol_mps: 0.1
  tilt_max_deg: 5.0
  rate_norm_max_dps: 10.0
  min_plans_applied: 2
  required_plan_reasons: [first_plan, phase_change]
