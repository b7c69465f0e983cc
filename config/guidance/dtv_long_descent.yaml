# DTV single-engine: a LONG, gentle DESCENT (v_max 6 m/s, at least 40 s) from 100 m to a pad 150 m away:
# the case where path constraints held at the nodes only cut the glide cone between them (issue 10).
# Vehicle data from config/vehicles/dtv_single.yaml (mass with some fuel burnt during the ascent).
name: dtv_long_descent
gravity_I_mps2: [-9.80665, 0.0, 0.0]
vehicle:
  mass_kg: 62.0
  mass_dry_kg: 52.0
  alpha_s_per_m: 4.0e-5
  thrust_min_N: 130.0
  thrust_max_N: 900.0
  thrust_rate_max_Nps: 600.0
  tilt_max_deg: 30.0
  beta_per_m: 1.0e-4
  nu_D: 0.05
initial:
  r_I_m: [100.0, -10.0, 170.0]
  v_I_mps: [0.0, 0.0, 0.0]
  thrust_I_N: [608.01, 0.0, 0.0]   # hover: m0 |g|
target:
  r_I_m: [4.0, -100.0, 50.0]
  v_I_mps: [-0.5, 0.0, 0.0]
  r_tol_m: 0.1
  v_tol_mps: 0.05
constraints:
  glide_apex_I_m: [0.0, -100.0, 50.0]   # landing pad
  glide_slope_deg: 30.0
  v_max_mps: 6.0
cost:
  lambda1: 1.0e-3
  lambda2: 100.0
  kind: min_fuel
time:
  tf_min_s: 40.0
  tf_max_s: 120.0
solver:
  nodes: 30
  deadline_s: 2.0   # desktop examples on a shared machine; flight uses the 0.5 s default
