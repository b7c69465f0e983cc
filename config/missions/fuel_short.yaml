# Fuel-short landing target: the vehicle starts with 0.9 kg of fuel (52.9 kg, dry 52 kg) and is sent to
# a pad 340 m West. After start-up, takeoff and the ascent to 30 m ~0.65 kg are left: not enough to fly
# 340 m (the reachability bound makes the guidance solve the min-landing-error variant, eq. 32, and the
# pad is declared unreachable at the phase change, 13.6 s).
# Expected outcome (changed, defect 8 of issue 10): the shortage is declared (fuel_short) and the safe
# action, a vertical landing where the vehicle is, lands softly. Before, the min-error plans were flown
# to the end: they climb to 74-142 m and glide on ~0.5 kg, a state from which no vertical landing is
# possible (from 100 m it needs ~1 kg). Any loss of the plan was then fatal or off the bound: seed 5
# lost 56 m of lateral tracking at saturated thrust and landed 53 m off (bound 25 m); at 70774fd seed 7
# replanned into a failed solve, flew the emergency landing back towards the takeoff pad, ran its tank
# dry at 48 s (engine_failed) and fell at 42.7 m/s, 292 m off, undeclared. The flight software now keeps
# 1.5 x the fuel of a vertical landing from where it is (flight_sw monitor, docs/flight_sw.md) and
# declares fuel_short when the min-error climb reaches that reserve: seeds 0-11 declare at 15.98-16.18 s
# (~32 m, climbing), land 4-5 m from the takeoff pad at 0.498-0.503 m/s with 0.065-0.129 kg left.
# The landing error to `far` is not judged (the pad cannot be reached); safe_touchdown judges the
# vertical landing (0.5 +/- 0.1 m/s, upright); declare_by_s 20 s: by then every seed's min-error climb
# was above 75 m, beyond any vertical landing on the fuel left (a later declaration is too late).
name: fuel_short
description: Pad 340 m away with 0.9 kg of fuel, min-landing-error plan, fuel shortage declared
expected_outcome: fuel_short declared by 20 s, vertical landing where the vehicle is, upright at 0.5 +/- 0.1 m/s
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
  expect: declared_infeasible
  infeasibility: fuel_short
  declare_by_s: 20.0
  safe_touchdown: true
  landing_pad: far
  touchdown_vz_mps: 0.5
  touchdown_vz_tol_mps: 0.1
  tilt_max_deg: 5.0
  rate_norm_max_dps: 10.0
