# 24 hours at sea, for scale and speed tests (not run by the test suite).
name: day
description: >-
  24 h passage at 7-11 m/s (about 800 km) in sea state 3 with a course change every hour or
  two; full WGS-84 Earth. For scale tests of the estimators (memory, time per hour, output size).
excites: >-
  Long straight legs between turns: heading observability decays on each leg and returns in the
  turns; over 800 km the Earth model's curvature and gravity changes matter.
earth: wgs84
origin: {lat_deg: 55.0000, lon_deg: 2.0000, h_m: 0.0}
initial: {speed_m_s: 9.0, heading_deg: 10.0}
sea_state: {number: 3, direction_deg: 60, seed: 0}
imu_offset_m: [5.0, 0.0, -2.0]
imu: {rate_hz: 100}
gnss:
  rate_hz: 1
  lever_arm_m: [0.0, 0.0, -6.0]
  sigma_pos_m: [1.5, 1.5, 3.0]
  velocity: true
  sigma_vel_m_s: [0.05, 0.05, 0.1]
initial_sigma: {pos_m: [1.5, 1.5, 3.0], vel_m_s: [0.1, 0.1, 0.1], att_deg: [0.5, 0.5, 3.0]}
segments:
  - {type: cruise, duration_s: 5400}
  - {type: turn, angle_deg: 30, rate_deg_s: 0.5}
  - {type: cruise, duration_s: 7200}
  - {type: speed, to_m_s: 11.0, duration_s: 120}
  - {type: cruise, duration_s: 7200}
  - {type: turn, angle_deg: -45, rate_deg_s: 0.5}
  - {type: cruise, duration_s: 10800}
  - {type: speed, to_m_s: 7.0, duration_s: 120}
  - {type: cruise, duration_s: 7200}
  - {type: turn, angle_deg: 60, rate_deg_s: 1.0}
  - {type: cruise, duration_s: 10800}
  - {type: turn, angle_deg: -30, rate_deg_s: 0.5}
  - {type: cruise, duration_s: 10800}
  - {type: speed, to_m_s: 9.0, duration_s: 120}
  - {type: cruise, duration_s: 26350}
