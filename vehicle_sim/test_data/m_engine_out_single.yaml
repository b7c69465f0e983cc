name: engine_out_single
description: engine_out on a single-engine vehicle (load error)
vehicle: ../../config/vehicles/dtv_single.yaml
duration_s: 5.0
seed: 3
pads:
  - name: takeoff
    r_I_m: [0.0, 0.0, 0.0]
faults:
  - {type: engine_out, t_s: 20.0}
