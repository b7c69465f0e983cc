# The qualification test plan (issue 13): 882 1D + 1036 3D + 658 RTG = 2576 scenarios, each a base
# mission (bases/*.yaml) plus --set overrides, flown in the FES by `build/bin/campaign run`.
# Grammar and the split per class x variant x vehicle: docs/campaign.md.
#
# A parameter is {grid: [...]} (full factorial over the grid parameters of a group, enumerated by
# the row's index within its class x variant x vehicle group, first listed varies fastest),
# {uniform: [lo, hi]}, {normal: {mean: m, sigma3: s}, bounds: [lo, hi]} (3-sigma stated, redrawn
# until inside the bounds) or {choice: [...]} (uniform pick). Draws come from the scenario's own
# seed (splitmix64 of the campaign seed and the row index), so a row reruns alone.
# *_phase parameters are fractions of the estimated flight time (docs/campaign.md).
name: test_plan
seed: 1
timeout_s: 60          # per-scenario wall-clock limit (a run takes 0.2-0.6 s)
vehicles:
  single: ../vehicles/dtv_single.yaml
  triple: ../vehicles/dtv_triple.yaml

requirements:
  - {id: REQ-LAND-001, criterion: landing_error, text: "touchdown within 1 m (horizontal) of the expected pad"}
  - {id: REQ-LAND-002, criterion: touchdown_pad, text: "touchdown nearest the expected pad (not another pad)"}
  - {id: REQ-LAND-003, criterion: touchdown_vz, text: "touchdown vertical speed 0.5 +/- 0.1 m/s"}
  - {id: REQ-LAND-004, criterion: tilt, text: "tilt at touchdown <= 5 deg"}
  - {id: REQ-LAND-005, criterion: rate, text: "angular-rate norm at touchdown <= 10 deg/s"}
  - {id: REQ-GNC-001, criterion: plans, text: "the required optimal plans applied (first plan, phase change, retarget)"}
  - {id: REQ-MVM-001, criterion: outcome, text: "the expected outcome: a normal landing, or the declared safe action"}
  - {id: REQ-MVM-002, criterion: cannot_brake, text: "a propulsion fault that leaves no soft landing (truth certificate) is declared cannot_brake within 1 s and the vehicle lands vertically, upright, at most 1 m/s above the ideal-braking bound"}

classes:
  - class: 1D
    base: bases/1d.yaml
    counts:
      nominal: {single: 147, triple: 147}
      robust: {single: 147, triple: 147}
      fault: {single: 147, triple: 147}
    params:
      climb_altitude_m: {grid: [20, 30, 45, 60, 80, 100, 120, 135, 150]}
      abort_distance_m: {uniform: [10, 60]}
      abort_bearing_deg: {uniform: [0, 360]}
  - class: 3D
    base: bases/3d.yaml
    counts:
      nominal: {single: 174, triple: 174}
      robust: {single: 172, triple: 172}
      fault: {single: 172, triple: 172}
    params:
      climb_altitude_m: {grid: [20, 40, 60, 80, 100, 120, 150]}
      pad_bearing_deg: {grid: [0, 45, 90, 135, 180, 225, 270, 315]}   # from North towards East; 180 = behind
      pad_distance_m: {uniform: [10, 200]}
      abort_distance_m: {uniform: [10, 60]}
      abort_bearing_deg: {uniform: [0, 360]}
  - class: RTG
    base: bases/rtg.yaml
    counts:
      nominal: {single: 110, triple: 110}
      robust: {single: 110, triple: 110}
      fault: {single: 109, triple: 109}
    params:
      climb_altitude_m: {grid: [20, 50, 80, 110, 150]}
      # Phases of [liftoff, a lower bound of the touchdown time]; from 0.75 on ("late": the descent's
      # last seconds and landing guidance) at most 3.5 s before the bound, to a pad 3-25 m from the
      # landing pad (the divert policy accepts <= 30 m, > 1 m above the pad; docs/flight_sw.md);
      # earlier phases to far pads, at least 9 s before the bound (before landing guidance).
      retarget_phase: {grid: [0.15, 0.3, 0.45, 0.6, 0.75, 0.85, 0.92, 0.97]}
      pad_distance_m: {uniform: [10, 200]}
      pad_bearing_deg: {uniform: [0, 360]}
      retarget_distance_m: {uniform: [10, 200]}   # from the takeoff pad
      retarget_bearing_deg: {uniform: [0, 360]}
      abort_distance_m: {uniform: [10, 60]}
      abort_bearing_deg: {uniform: [0, 360]}
      late_retarget_distance_m: {uniform: [3, 25]}   # from the landing pad (late phases)

# Truth-model dispersions per variant (the flight software's design model stays nominal).
# `offset_from` adds the draw to a value of the vehicle file; `axes` disperses these components of a
# vector key (the others 0). Every key is read by vehicle_sim (docs/vehicle_sim.md, since 93dd5a1).
variants:
  nominal:
    params: {}
    dispersions: &expected
    - {key: initial.mass_kg, offset_from: mass.mass_wet_kg, normal: {mean: 0.0, sigma3: 0.5}, bounds: [-0.8, 0.0]}
    - {key: dispersions.drag_scale, normal: {mean: 1.0, sigma3: 0.15}, bounds: [0.8, 1.2]}
    - {key: dispersions.cd_axial_scale, normal: {mean: 1.0, sigma3: 0.15}, bounds: [0.8, 1.2]}
    - {key: dispersions.cd_lateral_scale, normal: {mean: 1.0, sigma3: 0.15}, bounds: [0.8, 1.2]}
    - {key: dispersions.cop_offset_m, normal: {mean: 0.0, sigma3: 0.05}, bounds: [-0.08, 0.08]}
    - {key: dispersions.com_offset_m, normal: {mean: 0.0, sigma3: 0.02}, bounds: [-0.03, 0.03]}
    - {key: dispersions.inertia_scale, normal: {mean: 1.0, sigma3: 0.1}, bounds: [0.85, 1.15]}
    - {key: dispersions.engine_tau_scale, normal: {mean: 1.0, sigma3: 0.15}, bounds: [0.8, 1.2]}
    - {key: dispersions.thrust_efficiency, normal: {mean: 1.0, sigma3: 0.02}, bounds: [0.97, 1.0]}
    - {key: dispersions.tsfc_scale, normal: {mean: 1.0, sigma3: 0.05}, bounds: [0.93, 1.07]}
    - {key: dispersions.vane_tau_scale, normal: {mean: 1.0, sigma3: 0.2}, bounds: [0.7, 1.3]}
    - {key: dispersions.sensor_noise_scale, uniform: [0.8, 1.2]}
    - {key: dispersions.sensor_bias_scale, uniform: [0.0, 1.0]}
    - {key: sensors.position_bias_m, axes: [0, 1, 2], normal: {mean: 0.0, sigma3: 0.03}, bounds: [-0.05, 0.05]}
    - {key: sensors.velocity_bias_mps, axes: [0, 1, 2], normal: {mean: 0.0, sigma3: 0.015}, bounds: [-0.02, 0.02]}
    - {key: sensors.attitude_bias_deg, axes: [0, 1, 2], normal: {mean: 0.0, sigma3: 0.1}, bounds: [-0.15, 0.15]}
    - {key: sensors.rate_bias_degps, axes: [0, 1, 2], normal: {mean: 0.0, sigma3: 0.05}, bounds: [-0.08, 0.08]}
    - {key: initial.r_I_m, axes: [1, 2], normal: {mean: 0.0, sigma3: 0.3}, bounds: [-0.5, 0.5]}
    - {key: initial.heading_deg, uniform: [-180, 180]}
  robust:
    dispersions:
    - {key: initial.mass_kg, offset_from: mass.mass_wet_kg, normal: {mean: 0.0, sigma3: 1.0}, bounds: [-1.5, 0.0]}
    - {key: dispersions.drag_scale, normal: {mean: 1.0, sigma3: 0.3}, bounds: [0.6, 1.4]}
    - {key: dispersions.cd_axial_scale, normal: {mean: 1.0, sigma3: 0.3}, bounds: [0.6, 1.4]}
    - {key: dispersions.cd_lateral_scale, normal: {mean: 1.0, sigma3: 0.3}, bounds: [0.6, 1.4]}
    - {key: dispersions.cop_offset_m, normal: {mean: 0.0, sigma3: 0.1}, bounds: [-0.15, 0.15]}
    - {key: dispersions.com_offset_m, normal: {mean: 0.0, sigma3: 0.04}, bounds: [-0.06, 0.06]}
    - {key: dispersions.inertia_scale, normal: {mean: 1.0, sigma3: 0.2}, bounds: [0.75, 1.25]}
    - {key: dispersions.engine_tau_scale, normal: {mean: 1.0, sigma3: 0.3}, bounds: [0.6, 1.4]}
    - {key: dispersions.thrust_efficiency, normal: {mean: 1.0, sigma3: 0.04}, bounds: [0.95, 1.0]}
    - {key: dispersions.tsfc_scale, normal: {mean: 1.0, sigma3: 0.1}, bounds: [0.85, 1.15]}
    - {key: dispersions.vane_tau_scale, normal: {mean: 1.0, sigma3: 0.4}, bounds: [0.5, 1.5]}
    - {key: dispersions.sensor_noise_scale, uniform: [1.0, 3.0]}
    - {key: dispersions.sensor_bias_scale, uniform: [0.0, 2.0]}
    - {key: sensors.position_bias_m, axes: [0, 1, 2], normal: {mean: 0.0, sigma3: 0.06}, bounds: [-0.1, 0.1]}
    - {key: sensors.velocity_bias_mps, axes: [0, 1, 2], normal: {mean: 0.0, sigma3: 0.03}, bounds: [-0.04, 0.04]}
    - {key: sensors.attitude_bias_deg, axes: [0, 1, 2], normal: {mean: 0.0, sigma3: 0.2}, bounds: [-0.3, 0.3]}
    - {key: sensors.rate_bias_degps, axes: [0, 1, 2], normal: {mean: 0.0, sigma3: 0.1}, bounds: [-0.15, 0.15]}
    - {key: initial.r_I_m, axes: [1, 2], normal: {mean: 0.0, sigma3: 0.3}, bounds: [-0.5, 0.5]}
    - {key: initial.heading_deg, uniform: [-180, 180]}
    params:
      wind_speed_mps: {uniform: [0, 10]}
      wind_bearing_deg: {uniform: [0, 360]}     # direction the air moves towards, from North to East
      turbulence_w20_mps: {uniform: [0, 10]}    # MIL-F-8785C W20 (sigma_w = 0.1 W20)
      gust_speed_mps: {uniform: [5, 15]}
      gust_bearing_deg: {uniform: [0, 360]}
      gust_phase: {uniform: [0.0, 1.0]}         # any phase, including the last metres
      gust_duration_s: {uniform: [1.0, 3.0]}
  fault:
    dispersions: *expected
    params:
      fault_kind: {grid: [thrust_range, thrust_efficiency, vane_range, engine_out]}
      fault_phase: {uniform: [0.0, 0.97]}       # of the touchdown's lower bound: t = 0 to before touchdown
      thrust_max_fraction: {uniform: [0.72, 0.9]}   # of the vehicle's thrust_max_N
      thrust_min_fraction: {uniform: [0.15, 0.35]}  # of the vehicle's thrust_max_N
      thrust_efficiency: {uniform: [0.85, 0.98]}
      vane_max_deg: {uniform: [5, 20]}
      thrust_max_weight_fraction: {uniform: [0.75, 0.93]}   # infeasible rows only
      thrust_min_weight_fraction: {uniform: [1.1, 1.3]}     # infeasible rows only
    # engine_out only on the triple; the single flies the other kinds in its place.
    fault_kinds:
      thrust_range: {vehicles: [single, triple]}
      thrust_efficiency: {vehicles: [single, triple]}
      vane_range: {vehicles: [single, triple]}
      engine_out: {vehicles: [triple]}   # one engine of three stops at t_s (vehicle_sim 93dd5a1)
    # Every 17th fault row (6-10 per group, 48 in all; 17 is prime to the 3-4 kinds): a thrust range no flight can use, kinds
    # alternating: T_max = 0.75-0.93 x take-off weight (thrust_below_weight) or T_min = 1.1-1.3 x
    # weight (min_thrust_above_weight), before the touchdown; the row expects `declared_infeasible`
    # with that reason by the fault time (or liftoff) + 1 s, and a safe action (docs/flight_sw.md).
    infeasible: {every: 17, kinds: [thrust_below_weight, min_thrust_above_weight]}
    # A thrust loss in the last seconds of a fast descent can leave no soft landing at all: the landing
    # rows also pass on a `cannot_brake` declaration that the simulator's braking certificate confirms
    # (declared within 1 s of the fault, vertical landing <= bound + 1 m/s; docs/missions.md).
    landing_criteria: {allow_cannot_brake: true}
