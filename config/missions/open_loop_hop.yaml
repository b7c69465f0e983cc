# Open-loop hop of the single-engine DTV: engine start, spool-up, a short vertical hop on a scheduled
# thrust profile, touchdown on the takeoff pad. Open loop: no feedback, so the touchdown speed is
# whatever the profile gives (the flight software closes the loop in later missions).
name: open_loop_hop
description: Engine start at 0.5 s, idle until 6 s, thrust ramp to lift off, short hop, slow descent
expected_outcome: lifts off near 6.9 s, climbs to about 0.8 m, touches down upright on the takeoff pad near 11.8 s at about 0.7 m/s
vehicle: ../vehicles/dtv_single.yaml
duration_s: 16.0
seed: 1
gnc_rate_hz: 100
integrator:
  method: adams
  rel_tol: 1.0e-6
  abs_tol: 1.0e-6
pads:
  - name: takeoff
    r_I_m: [0.0, 0.0, 0.0]
environment:
  gravity_mps2: 9.80665
  atmosphere:
    pad_altitude_m: 0.0
    temperature_offset_K: 0.0
  wind:
    steady_I_mps: [0.0, 0.0, 0.0]
sensors:
  position_noise_m: 0.02
  velocity_noise_mps: 0.01
  attitude_noise_deg: 0.1
  rate_noise_degps: 0.1
  mass_noise_kg: 0.05
  thrust_noise_N: 2.0
open_loop:
  engine_start_s: 0.5
  shutdown_s: 14.0
  profile:
    - {t_s: 0.0, thrust_N: 130.0}
    - {t_s: 6.0, thrust_N: 130.0}
    - {t_s: 7.0, thrust_N: 700.0}   # lifts off when T > m g (~604 N), near 6.9 s
    - {t_s: 7.6, thrust_N: 700.0}
    - {t_s: 8.0, thrust_N: 560.0}   # brake the climb
    - {t_s: 8.8, thrust_N: 560.0}
    - {t_s: 9.2, thrust_N: 585.0}   # slightly below the weight: slow descent
    - {t_s: 12.5, thrust_N: 585.0}
    - {t_s: 13.0, thrust_N: 130.0}  # idle on the pad, then shutdown
