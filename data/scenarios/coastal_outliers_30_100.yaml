# coastal.yaml with GNSS outliers: 3% of the fixes off by 30-100 m (3D, uniform length, random
# direction), realistic mode. seed_name: coastal draws every other error as coastal does for the
# same seed, so its runs pair with coastal's (data/suites/outliers.yaml). Keep the rest equal to
# coastal.yaml.
name: coastal_outliers_30_100
seed_name: coastal
description: >-
  30 min coastal passage at 5-10 m/s (about 15 km): course changes of 30-120 deg at 1-2 deg/s
  and speed changes, in sea state 4; full WGS-84 Earth, antenna 5 m above and 1 m forward of
  the IMU.
excites: >-
  Turns every few minutes keep heading and the horizontal accelerometer biases observable;
  long straight legs in between show how fast heading observability decays. The waves add
  roll, pitch and heave with periods of 6-15 s, exercising coning and sculling.
earth: wgs84
origin: {lat_deg: 59.5000, lon_deg: 10.6000, h_m: 0.0}
initial: {speed_m_s: 8.0, heading_deg: 30.0}
# Sea state 4 (Hs 1.875 m, Tp 8.8 s, WMO / Lee & Bales; docs/waves.md), waves travelling towards
# 200 deg (from the north-north-east): the legs meet them on the bow, the beam and the quarter.
sea_state: {number: 4, direction_deg: 200, seed: 0}
imu_offset_m: [5.0, 0.0, -2.0]   # the IMU 5 m forward of and 2 m above the rotation centre (b)
imu: {rate_hz: 100}
gnss:
  rate_hz: 1
  lever_arm_m: [1.0, 0.0, -5.0]
  sigma_pos_m: [1.5, 1.5, 3.0]
  velocity: true
  sigma_vel_m_s: [0.05, 0.05, 0.1]
  errors:
    outlier_probability: 0.03
    outlier_range_m: [30, 100]
initial_sigma: {pos_m: [1.5, 1.5, 3.0], vel_m_s: [0.1, 0.1, 0.1], att_deg: [0.5, 0.5, 3.0]}
segments:
  - {type: cruise, duration_s: 120}
  - {type: turn, angle_deg: 45, rate_deg_s: 1.0}
  - {type: cruise, duration_s: 200}
  - {type: speed, to_m_s: 5.0, duration_s: 60}
  - {type: turn, angle_deg: -90, rate_deg_s: 1.5}
  - {type: cruise, duration_s: 150}
  - {type: speed, to_m_s: 8.0, duration_s: 60}
  - {type: turn, angle_deg: 30, radius_m: 500}
  - {type: cruise, duration_s: 300}
  - {type: turn, angle_deg: -60, rate_deg_s: 1.0}
  - {type: cruise, duration_s: 200}
  - {type: speed, to_m_s: 10.0, duration_s: 60}
  - {type: turn, angle_deg: 120, rate_deg_s: 2.0}
  - {type: cruise, duration_s: 200}
  - {type: speed, to_m_s: 8.0, duration_s: 60}
  - {type: cruise, duration_s: 107.4}
