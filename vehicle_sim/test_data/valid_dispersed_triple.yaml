name: dispersed_triple
description: every dispersion key, a heading and an engine_out on the triple-engine vehicle
vehicle: ../../config/vehicles/dtv_triple.yaml
duration_s: 5.0
seed: 3
pads:
  - name: takeoff
    r_I_m: [0.0, 0.0, 0.0]
initial:
  heading_deg: 30.0
faults:
  - {type: engine_out, t_s: 20.0}
dispersions:
  drag_scale: 2.0
  cd_axial_scale: 1.5
  cd_lateral_scale: 0.5
  cop_offset_m: 0.05
  com_offset_m: 0.1
  inertia_scale: 1.25
  engine_tau_scale: 2.0
  thrust_efficiency: 0.9
  tsfc_scale: 1.5
  vane_tau_scale: 2.0
  sensor_noise_scale: 3.0
  sensor_bias_scale: 0.5
