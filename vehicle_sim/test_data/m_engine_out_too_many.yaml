name: engine_out_too_many
description: three engine_out faults on a three-engine vehicle (load error)
vehicle: ../../config/vehicles/dtv_triple.yaml
duration_s: 5.0
seed: 3
pads:
  - name: takeoff
    r_I_m: [0.0, 0.0, 0.0]
faults:
  - {type: engine_out, t_s: 1.0}
  - {type: engine_out, t_s: 2.0}
  - {type: engine_out, t_s: 3.0}
