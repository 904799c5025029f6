# trawler.yaml with GNSS outliers of 30-100 m: 3% of the fixes. seed_name: trawler draws every
# other error as trawler does for the same seed (the outliers have their own stream).
name: trawler_big_outliers
seed_name: trawler
description: >-
  45 min survey at 4 m/s: five parallel lines of about 2 km joined by 180 deg turns of 100 m
  radius, in sea state 5, with three 90 s GNSS outages on the lines and a differential GNSS
  receiver; full WGS-84 Earth, antenna 6 m above and 1 m aft of the IMU.
excites: >-
  The re-acquisition of GNSS after an outage: on the long straight lines heading is only weakly
  observable, so with realistic sensors the INS drifts further than its covariance admits during
  each outage. The turns make heading and the horizontal accelerometer biases observable again.
earth: wgs84
origin: {lat_deg: 62.0000, lon_deg: 5.0000, h_m: 0.0}
initial: {speed_m_s: 4.0, heading_deg: 0.0}
# Sea state 5 (Hs 3.25 m, Tp 9.7 s; docs/waves.md), waves travelling towards 60 deg.
sea_state: {number: 5, direction_deg: 60, seed: 0}
imu_offset_m: [3.0, 0.0, -1.0]
imu: {rate_hz: 100}
gnss:
  rate_hz: 1
  lever_arm_m: [-1.0, 0.0, -6.0]
  sigma_pos_m: [1.5, 1.5, 3.0]
  velocity: true
  sigma_vel_m_s: [0.05, 0.05, 0.1]
  errors:
    # Realistic mode only: as trawler.yaml, with outliers of 30-100 m (3D length, uniform).
    gm_sigma_pos_m: [0.2, 0.2, 0.4]
    gm_tau_pos_s: 60
    gm_sigma_vel_m_s: [0.01, 0.01, 0.02]
    gm_tau_vel_s: 10
    outlier_probability: 0.03
    outlier_range_m: [30, 100]
    latency_s: 0.05
    outages_s: [[600, 690], [1300, 1390], [2000, 2090]]
initial_sigma: {pos_m: [1.5, 1.5, 3.0], vel_m_s: [0.1, 0.1, 0.1], att_deg: [0.5, 0.5, 3.0]}
segments:
  - {type: cruise, duration_s: 480}
  - {type: turn, angle_deg: 180, radius_m: 100}
  - {type: cruise, duration_s: 480}
  - {type: turn, angle_deg: -180, radius_m: 100}
  - {type: cruise, duration_s: 480}
  - {type: turn, angle_deg: 180, radius_m: 100}
  - {type: cruise, duration_s: 480}
  - {type: turn, angle_deg: -180, radius_m: 100}
  - {type: cruise, duration_s: 464}
