# DTV single-engine demonstrator: truth model of vehicle_sim and design model of flight_sw.
# Units are in the key names. "ref" = the reference paper's published values; "assumed" = a physically
# plausible value chosen here (documented in docs/vehicle_sim.md).
name: dtv_single
description: Jet-powered VTOL demonstrator, one small turbojet, thrust vectored by two vane pairs
mass:
  mass_wet_kg: 61.6            # ref: take-off mass
  mass_dry_kg: 52.0            # assumed: 9.6 kg of fuel (about 4 min at hover with alpha below)
  inertia_diag_kgm2: [1.2, 8.0, 8.0]  # assumed: solid cylinder, 0.4 m diameter, 1.2 m, 61.6 kg:
                                      # Ixx = m r^2 / 2 = 1.23, Iyy = Izz = m (3 r^2 + h^2) / 12 = 8.0
  height_m: 1.2                # ref
engine:
  engine_count: 1              # ref
  thrust_min_N: 130.0          # ref: idle thrust
  thrust_max_N: 900.0          # ref: sea-level maximum thrust
  thrust_rate_max_Nps: 600.0   # assumed: spool-rate limit of a ~1 kN class turbojet (eq. 17)
  time_constant_s: 0.35        # assumed: spool lag of a small turbojet (eq. 17)
  alpha_s_per_m: 4.0e-5        # assumed: TSFC ~1.4 kg/(daN h) = 1.4 / (10 N * 3600 s) = 3.9e-5 s/m (eq. 1)
  beta_per_m: 1.0e-4           # assumed: -1 % of T_max per 100 m (density lapse near the ground, eq. 18)
  nu_D: 0.05                   # assumed: 5 % thrust loss at full vane deflection (eq. 18)
  startup_time_s: 5.0          # assumed: start sequence to stable idle
  lever_thrust_m: 0.6          # assumed: CoM to vane hinge line, half the height (eq. 8)
vanes:
  deflection_max_deg: 30.0     # ref: +-30 deg
  rate_max_degps: 300.0        # assumed: hobby-grade high-torque servo (~0.2 s / 60 deg)
  time_constant_s: 0.03        # assumed: servo first-order lag
  roll_gain_m: 0.05            # assumed: roll moment per N of thrust per rad of differential deflection
aero:
  cd_area_axial_m2: 0.08       # assumed: Cd ~0.64 on the 0.126 m^2 cross-section of a 0.4 m cylinder (eq. 9a)
  cd_area_lateral_m2: 0.45     # assumed: Cd ~0.94 on the 1.2 m x 0.4 m side area (eq. 9a)
  ram_drag_s_per_m: 0.00222222 # assumed: k = 1 / v_exhaust, v_exhaust ~450 m/s (eq. 9b)
  lever_pressure_m: 0.1        # assumed: centre of pressure 0.1 m above the CoM (eq. 9)
