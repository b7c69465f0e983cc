name: test_mission
description: malformed-file fixture
vehicle: ../../config/vehicles/dtv_single.yaml
duration_s: 5.0
seed: 3
gnc_rate_hz: 100
integrator:
  method: adams
  rel_tol: 1.0e-6
  abs_tol: 1.0e-6
pads:
  - name: takeoff
    r_I_m: [0.0, 0.0, 0.0]
  - name: landing
    r_I_m: [0.0, 10.0, 0.0]
environment:
  wind:
    steady_I_mps: [0.0, 1.0, 0.0]
    gusts:
      - {start_s: 2.0, duration_s: 2.0, speed_mps: 14.0, towards_I: [0.0, -1.0, 0.0]}
faults:
  - {type: thrust_range, t_s: 3.0, thrust_min_N: 800.0, thrust_max_N: 700.0}
  - {type: vane_range, t_s: 3.5, vane_max_deg: 10.0}
open_loop:
  engine_start_s: 0.5
  profile:
    - {t_s: 0.0, thrust_N: 130.0}
    - {t_s: 4.0, thrust_N: 500.0}
flight_sw:
  anything: the flight software validates this section
pass_criteria:
  position_error_max_m: 1.0
