name: test_vehicle
mass:
  mass_wet_kg: 61.6
  mass_dry_kg: 52.0
  inertia_diag_kgm2: [1.2, 8.0, 8.0
  height_m: 1.2
engine:
  engine_count: 1
  thrust_min_N: 130.0
  thrust_max_N: 900.0
  thrust_rate_max_Nps: 600.0
  time_constant_s: 0.35
  alpha_s_per_m: 4.0e-5
  beta_per_m: 1.0e-4
  nu_D: 0.05
  startup_time_s: 5.0
  lever_thrust_m: 0.6
vanes:
  deflection_max_deg: 30.0
  rate_max_degps: 300.0
  time_constant_s: 0.03
  roll_gain_m: 0.05
aero:
  cd_area_axial_m2: 0.08
  cd_area_lateral_m2: 0.45
  ram_drag_s_per_m: 0.00222222
  lever_pressure_m: 0.1
