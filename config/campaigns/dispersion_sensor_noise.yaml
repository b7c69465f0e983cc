# Dispersion analysis (issue 13, Figure 11): one factor at a time, sensor noise level (x0.5 to x4 of the nominal sigmas); G&C settings fixed, no other
# dispersion. 3D missions on the single-engine vehicle, 10 rows per value (pads and climbs on the
# test plan's grids, sensor noise draws from each row's seed). Run like the test plan:
#   build/bin/campaign run --campaign config/campaigns/dispersion_sensor_noise.yaml --out out/dispersion_sensor_noise
# runs.csv has a factor column (name=value) and the value in d.dispersions.sensor_noise_scale.
name: dispersion_sensor_noise
seed: 11
timeout_s: 60
vehicles: {single: ../vehicles/dtv_single.yaml}
requirements:
  - {id: REQ-LAND-001, criterion: landing_error, text: "touchdown within 1 m (horizontal) of the expected pad"}
  - {id: REQ-LAND-003, criterion: touchdown_vz, text: "touchdown vertical speed 0.5 +/- 0.1 m/s"}
  - {id: REQ-LAND-004, criterion: tilt, text: "tilt at touchdown <= 5 deg"}
  - {id: REQ-GNC-001, criterion: plans, text: "the required optimal plans applied"}
  - {id: REQ-MVM-001, criterion: outcome, text: "the expected outcome"}
classes:
  - class: 3D
    base: bases/3d.yaml
    counts: {nominal: {single: 10}}
    params:
      climb_altitude_m: {grid: [50, 100]}
      pad_bearing_deg: {grid: [0, 72, 144, 216, 288]}
      pad_distance_m: {uniform: [50, 150]}
variants:
  nominal: {params: {}, dispersions: []}
factor: {name: sensor_noise, key: dispersions.sensor_noise_scale, values: [0.5, 1, 2, 3, 4]}
