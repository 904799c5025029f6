# Slow manoeuvring in a harbour: many tight turns, speed changes, stops.
name: harbour
description: >-
  Leave the berth, thread a harbour at 1.5-4 m/s with tight turns (radii 20-50 m, up to
  5.7 deg/s) and return to rest; about 15 min, full WGS-84 Earth, antenna 3 m above the IMU.
excites: >-
  Frequent turns and speed changes: heading, all horizontal accelerometer biases and the
  gyro biases are well observable; the lever arm matters in every turn.
earth: wgs84
origin: {lat_deg: 63.4400, lon_deg: 10.4000, h_m: 0.0}
initial: {speed_m_s: 0.0, heading_deg: 270.0}
imu: {rate_hz: 100}
gnss:
  rate_hz: 1
  lever_arm_m: [0.5, 0.0, -3.0]
  sigma_pos_m: [1.5, 1.5, 3.0]
  velocity: true
  sigma_vel_m_s: [0.05, 0.05, 0.1]
initial_sigma: {pos_m: [1.5, 1.5, 3.0], vel_m_s: [0.05, 0.05, 0.05], att_deg: [0.5, 0.5, 3.0]}
segments:
  - {type: cruise, duration_s: 20}            # moored
  - {type: speed, to_m_s: 3.0, duration_s: 40}
  - {type: turn, angle_deg: 90, radius_m: 40}
  - {type: cruise, duration_s: 60}
  - {type: turn, angle_deg: -120, radius_m: 30}
  - {type: speed, to_m_s: 1.5, duration_s: 30}
  - {type: turn, angle_deg: 180, radius_m: 20}
  - {type: cruise, duration_s: 60}
  - {type: speed, to_m_s: 4.0, duration_s: 40}
  - {type: turn, angle_deg: -90, rate_deg_s: 5.0}
  - {type: cruise, duration_s: 90}
  - {type: turn, angle_deg: 135, radius_m: 50}
  - {type: speed, to_m_s: 2.0, duration_s: 30}
  - {type: turn, angle_deg: -180, radius_m: 25}
  - {type: cruise, duration_s: 60}
  - {type: turn, angle_deg: 90, rate_deg_s: 4.0}
  - {type: cruise, duration_s: 40}
  - {type: turn, angle_deg: -90, radius_m: 30}
  - {type: cruise, duration_s: 50}
  - {type: speed, to_m_s: 0.0, duration_s: 40}
  - {type: cruise, duration_s: 30}            # moored again
