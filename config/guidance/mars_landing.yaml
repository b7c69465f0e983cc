# Mars powered descent (planetary scale: tonnes and kN), after the case of Acikmese & Ploen (2007),
# "Convex programming approach to powered descent guidance for Mars landing", JGCD 30(5), as commonly
# reproduced: m0 = 1905 kg, m_dry = 1505 kg, Isp = 225 s (alpha = 1/(Isp g0)), six 3100 N engines canted
# 27 deg (T_bar = 6 * 3100 * cos 27 deg = 16573 N), throttle 0.3..0.8 T_bar, Mars g = 3.7114 m/s^2,
# start 1.5 km up and 2 km downrange moving down at 75 m/s and towards the pad at 100 m/s. No thrust-rate,
# tilt, speed or altitude-thrust limits in that case (switched off); glide slope 4 deg from horizontal.
# Frames: Up-East-North; the pad is the origin.
name: mars_landing
gravity_I_mps2: [-3.7114, 0.0, 0.0]
vehicle:
  mass_kg: 1905.0
  mass_dry_kg: 1505.0
  alpha_s_per_m: 4.5324e-4
  thrust_min_N: 4971.8
  thrust_max_N: 13258.1
  thrust_rate_max_Nps: 1.0e5
  tilt_max_deg: 90.0
initial:
  r_I_m: [1500.0, 2000.0, 0.0]
  v_I_mps: [-75.0, -100.0, 0.0]
  thrust_I_N: [7000.0, 0.0, 0.0]
target:
  r_I_m: [0.0, 0.0, 0.0]
  v_I_mps: [0.0, 0.0, 0.0]
  r_tol_m: 1.0
  v_tol_mps: 0.1
constraints:
  glide_apex_I_m: [0.0, 0.0, 0.0]
  glide_slope_deg: 4.0
  v_max_mps: 200.0
  enable_max_speed: false
  enable_tilt: false
  enable_thrust_rate: false
  enable_altitude_thrust: false
cost:
  lambda1: 1.0e-6
  lambda2: 0.0
  kind: min_fuel
time:
  tf_min_s: 10.0
  tf_max_s: 150.0
solver:
  nodes: 30
  deadline_s: 2.0   # desktop examples on a shared machine; flight uses the 0.5 s default
