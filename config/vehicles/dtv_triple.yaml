# DTV triple-engine demonstrator: three engines lumped into one equivalent thrust line.
# Units are in the key names. "ref" = the reference paper; "assumed" = chosen here (docs/vehicle_sim.md).
name: dtv_triple
description: Jet-powered VTOL demonstrator, three small turbojets lumped, two vane pairs
mass:
  mass_wet_kg: 126.62          # ref: take-off mass
  mass_dry_kg: 108.0           # assumed: 18.6 kg of fuel
  inertia_diag_kgm2: [5.7, 18.0, 18.0]  # assumed: solid cylinder, 0.6 m diameter, 1.2 m, 126.62 kg:
                                        # Ixx = m r^2 / 2 = 5.7, Iyy = Izz = m (3 r^2 + h^2) / 12 = 18.0
  height_m: 1.2                # ref
engine:
  engine_count: 3              # ref (an engine_out fault stops one: range, rate, T_g x 2/3, docs/vehicle_sim.md)
  thrust_min_N: 390.0          # ref: 3 x 130 N idle
  thrust_max_N: 2700.0         # ref: 3 x 900 N
  thrust_rate_max_Nps: 1800.0  # assumed: 3 x 600 N/s
  time_constant_s: 0.35        # assumed: same engines as dtv_single
  alpha_s_per_m: 4.0e-5        # assumed: same engines (TSFC ~1.4 kg/(daN h))
  beta_per_m: 1.0e-4           # assumed: as dtv_single
  nu_D: 0.05                   # assumed: as dtv_single
  startup_time_s: 5.0          # assumed: engines started together
  lever_thrust_m: 0.6          # assumed: half the height
vanes:
  deflection_max_deg: 30.0     # ref
  rate_max_degps: 300.0        # assumed: as dtv_single
  time_constant_s: 0.03        # assumed: as dtv_single
  roll_gain_m: 0.08            # assumed: wider vane span (engines spread over 0.6 m)
aero:
  cd_area_axial_m2: 0.18       # assumed: Cd ~0.64 on the 0.283 m^2 cross-section of a 0.6 m cylinder
  cd_area_lateral_m2: 0.68     # assumed: Cd ~0.94 on the 1.2 m x 0.6 m side area
  ram_drag_s_per_m: 0.00222222 # assumed: k = 1 / v_exhaust, v_exhaust ~450 m/s
  lever_pressure_m: 0.1        # assumed: as dtv_single
