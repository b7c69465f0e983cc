name: heading_and_q
description: initial heading_deg and q_BI both given (load error)
vehicle: ../../config/vehicles/dtv_single.yaml
duration_s: 5.0
seed: 3
pads:
  - name: takeoff
    r_I_m: [0.0, 0.0, 0.0]
initial:
  q_BI: [1.0, 0.0, 0.0, 0.0]
  heading_deg: 30.0
