# Open-loop hop into a discrete gust: the same profile as open_loop_hop with a 14 m/s gust towards
# the West from 8 s for 2 s (1-cos ramps of 0.3 s) and light Dryden turbulence. Open loop: the gust
# tips the vehicle and it drifts; nothing corrects it. Shows the wind models and the touchdown record.
name: open_loop_gust
description: Open-loop hop with a 14 m/s westward gust at 8 s for 2 s and light turbulence
expected_outcome: lifts off, is pushed West and tilted by the gust, touches down tilted off the pad
vehicle: ../vehicles/dtv_single.yaml
duration_s: 16.0
seed: 7
gnc_rate_hz: 100
integrator:
  method: adams
  rel_tol: 1.0e-6
  abs_tol: 1.0e-6
pads:
  - name: takeoff
    r_I_m: [0.0, 0.0, 0.0]
  - name: landing
    r_I_m: [0.0, 0.0, 0.0]
touchdown_pad: landing
environment:
  wind:
    steady_I_mps: [0.0, 0.0, 1.0]
    gusts:
      - {start_s: 8.0, duration_s: 2.0, speed_mps: 14.0, towards_I: [0.0, -1.0, 0.0],
         shape: one_minus_cos, ramp_s: 0.3}
    turbulence:
      enabled: true
      wind_speed_20ft_mps: 5.0
sensors:
  position_noise_m: 0.02
  velocity_noise_mps: 0.01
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
