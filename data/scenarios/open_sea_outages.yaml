# Two hours in the open sea, sea state 5, with GNSS outages of 60, 120 and 300 s.
name: open_sea_outages
description: >-
  2 h open-sea passage at 6-10 m/s in sea state 5 with course changes every 10-20 min and three
  GNSS outages (60, 120 and 300 s, the last one during a turn); full WGS-84 Earth, antenna 8 m
  above and 2 m aft of the IMU, IMU 10 m forward of the rotation centre.
excites: >-
  Dead reckoning through the outages shows what the filter learnt of the biases and the heading
  before each: the 300 s outage starts on a straight leg and ends after a 60 deg turn. Sea state
  5 gives several degrees of roll and pitch and over a metre of heave.
earth: wgs84
origin: {lat_deg: 58.0000, lon_deg: 4.0000, h_m: 0.0}
initial: {speed_m_s: 8.0, heading_deg: 250.0}
# Sea state 5 (Hs 3.25 m, Tp 9.7 s; docs/waves.md), waves travelling towards 100 deg.
sea_state: {number: 5, direction_deg: 100, seed: 0}
imu_offset_m: [10.0, 0.0, -1.0]
imu: {rate_hz: 100}
gnss:
  rate_hz: 1
  lever_arm_m: [-2.0, 0.0, -8.0]
  sigma_pos_m: [1.5, 1.5, 3.0]
  velocity: true
  sigma_vel_m_s: [0.05, 0.05, 0.1]
  errors:
    # Realistic mode only: correlated error, rare outliers, 50 ms latency. Outages: both modes.
    gm_sigma_pos_m: [0.8, 0.8, 1.5]
    gm_tau_pos_s: 120
    gm_sigma_vel_m_s: [0.02, 0.02, 0.04]
    gm_tau_vel_s: 10
    outlier_probability: 0.005
    outlier_size_m: 15
    latency_s: 0.05
    outages_s: [[1500, 1560], [3300, 3420], [5400, 5700]]
initial_sigma: {pos_m: [1.5, 1.5, 3.0], vel_m_s: [0.1, 0.1, 0.1], att_deg: [0.5, 0.5, 3.0]}
segments:
  - {type: cruise, duration_s: 600}
  - {type: turn, angle_deg: 40, rate_deg_s: 1.0}
  - {type: cruise, duration_s: 700}
  - {type: speed, to_m_s: 10.0, duration_s: 90}
  - {type: cruise, duration_s: 400}
  - {type: turn, angle_deg: -70, rate_deg_s: 1.5}
  - {type: cruise, duration_s: 900}
  - {type: speed, to_m_s: 6.0, duration_s: 90}
  - {type: cruise, duration_s: 600}
  - {type: turn, angle_deg: 90, rate_deg_s: 1.0}
  - {type: cruise, duration_s: 700}
  - {type: cruise, duration_s: 500}
  - {type: turn, angle_deg: 60, rate_deg_s: 0.5}
  - {type: cruise, duration_s: 900}
  - {type: speed, to_m_s: 8.0, duration_s: 60}
  - {type: cruise, duration_s: 1343.3}
