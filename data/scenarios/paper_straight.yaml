# The paper's first manoeuvre: from rest, mostly along-track acceleration, ~130 m in 180 s.
# Format: docs/voyages.md. Angles in degrees, speeds in m/s, times in s.
name: paper_straight
description: >-
  From rest with zero angular rates, accelerate to 1 m/s, cruise, slow to 0.5 m/s; 180 s,
  IMU 100 Hz, GPS 1 Hz, no lever arm, flat Earth (the paper's setting).
excites: >-
  Along-track acceleration only: the forward accelerometer bias and the roll/pitch tilt become
  observable from the speed changes; heading is weakly observable (no turns).
earth: flat
origin: {lat_deg: 60.0, lon_deg: 5.0, h_m: 0.0}
initial: {speed_m_s: 0.0, heading_deg: 30.0}
imu: {rate_hz: 100}
gnss:
  rate_hz: 1
  lever_arm_m: [0.0, 0.0, 0.0]
  sigma_pos_m: [2.5, 2.5, 2.5]
  velocity: false
initial_sigma: {pos_m: [2.5, 2.5, 2.5], vel_m_s: [0.05, 0.05, 0.05], att_deg: [0.5, 0.5, 2.0]}
segments:
  - {type: cruise, duration_s: 10}            # at rest
  - {type: speed, to_m_s: 1.0, duration_s: 40}
  - {type: cruise, duration_s: 80}
  - {type: speed, to_m_s: 0.5, duration_s: 30}
  - {type: cruise, duration_s: 20}
