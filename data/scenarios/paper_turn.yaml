# The paper's second manoeuvre: from rest, a yaw-rate manoeuvre over ~460 m in 180 s.
name: paper_turn
description: >-
  From rest with zero angular rates, accelerate to 3 m/s, turn 90 deg to starboard at 2 deg/s,
  cruise, turn 90 deg to port at 3 deg/s, cruise; 180 s, IMU 100 Hz, GPS 1 Hz, no lever arm,
  flat Earth (the paper's setting).
excites: >-
  Speed change and two turns: heading becomes observable through the centripetal acceleration,
  the horizontal accelerometer biases separate from the tilt.
earth: flat
origin: {lat_deg: 60.0, lon_deg: 5.0, h_m: 0.0}
initial: {speed_m_s: 0.0, heading_deg: 0.0}
imu: {rate_hz: 100}
gnss:
  rate_hz: 1
  lever_arm_m: [0.0, 0.0, 0.0]
  sigma_pos_m: [2.5, 2.5, 2.5]
  velocity: false
initial_sigma: {pos_m: [2.5, 2.5, 2.5], vel_m_s: [0.05, 0.05, 0.05], att_deg: [0.5, 0.5, 2.0]}
segments:
  - {type: cruise, duration_s: 10}            # at rest
  - {type: speed, to_m_s: 3.0, duration_s: 30}
  - {type: turn, angle_deg: 90, rate_deg_s: 2.0, ramp_s: 5}    # 50 s
  - {type: cruise, duration_s: 30}
  - {type: turn, angle_deg: -90, rate_deg_s: 3.0, ramp_s: 5}   # 35 s
  - {type: cruise, duration_s: 25}
