# The rtklibexplorer drive log (a car, consumer MEMS IMU, RTK GNSS, 549 s; BSD 3-Clause, not
# ours: it is read where it lives, ../shared/data/rtklibexplorer_drive/ beside the repository,
# and never committed). Mounting, offset and noise from the log's README ("What the log's
# author used"), which calls them a starting point.
name: rtklibexplorer_drive
platform: land                 # a car: the non-holonomic constraint may be used (off by default)
description: >-
  Car drive with a consumer MEMS IMU (100 Hz) and u-blox-class RTK GNSS (4 Hz, almost all
  fixed): residential hill streets, then tight manoeuvres in a flat parking lot. Stationary for
  the first ~37 s.
log_dir: ../../../../shared/data/rtklibexplorer_drive   # relative to this file; --log-dir
imu:
  file: imu_1934.csv
  mapping: imu_mapping.yaml
  tag: imu_1934.csv.tag
  timing: tick                 # rows by the IMU's own counter from the tag's start
  time_offset_s: -0.125        # the logging delay the README gives, on those tick times
  stamps: regular              # the logger stamps each row when it reads it: 3 ms RMS of read
                               # jitter about the IMU's own clock (docs/logs.md, "Stamps")
  noise:
    # White noise as the IMU sees it in the car, not on a bench: the Allan deviation at 1 s of
    # the log's own 33 s parked with the engine running, RMS over the axes (gyros 4.6e-4,
    # 7.2e-4, 7.8e-5; accelerometers 3.3e-3, 5.4e-3, 3.6e-3), against the README's 0.0038
    # deg/s/sqrt(Hz) (6.6e-5) and 70 ug/sqrt(Hz) (6.9e-4): engine and road shake a consumer
    # IMU on a car roof (docs/logs.md, "The drive log: why the filter was not honest").
    gyro_noise_rad_s_sqrt_hz: 5.0e-4
    accel_noise_m_s2_sqrt_hz: 4.0e-3
    gyro_bias_rw_rad_s2_sqrt_hz: 6.632251157578452e-07  # 3.8e-5 deg/s^2/sqrt(Hz)
    accel_bias_rw_m_s3_sqrt_hz: 6.864655e-05            # 7 ug/sqrt(s)
    gyro_bias_sigma_rad_s: 0.008726646259971648         # 0.5 deg/s turn-on (consumer MEMS)
    accel_bias_sigma_m_s2: 0.294                        # 30 mg turn-on
  # Beyond white noise and bias random walk: magnitudes typical of consumer MEMS datasheets
  # (not from the log's README), so the filter does not trust the model more than it deserves
  # (docs/estimators.md, "Honest noise"). Without them eskf rejects about twice as many fixes.
  unmodelled:
    gyro_scale: 0.01                          # 1%
    accel_scale: 0.01
    gyro_misalignment_rad: 0.005              # 0.3 deg
    accel_misalignment_rad: 0.005
    gyro_g_sensitivity_rad_s_per_m_s2: 1.8e-4 # 0.1 deg/s/g
    gyro_bias_instability_rad_s: 5.0e-5       # 10 deg/h
    accel_bias_instability_m_s2: 1.0e-3       # 0.1 mg
mounting:
  # IMU to body: roll 180, yaw 180, then the residual (0, -6.79, 5.35) deg (roll, pitch, yaw).
  sensor_to_body_deg: [[180, 0, 180], [0, -6.79, 5.35]]
  imu_m: [0, 0, -0.65]          # forward, right, down from the car's reference point
  antenna_m: [0, -0.05, -0.65]
gnss:
  file: gnss_1934_sf.pos
  quality: [1, 2, 5]           # RTK fixed, float and single (their sigmas below)
  # RTKLIB's own sigmas, at least 1 cm: the fixed ones (1 cm) are right for this receiver (the
  # batch's residuals: 0.6, 0.5, 1.0 cm); its float ones are not: on this log they state 1.4-1.9
  # cm and lie 24 cm from the fixed solution that follows. The float and single ones scaled as
  # the log's author does (x2, x5) and floored at what such solutions are worth.
  sigma_floor_pos_m: 0.01
  sigma_floor_vel_m_s: 0.02
  sigma_by_quality:
    2: {scale: 2, floor_pos_m: 0.3, floor_vel_m_s: 0.05}   # RTK float
    5: {scale: 5, floor_pos_m: 2.0, floor_vel_m_s: 0.2}    # single
  velocity: true
  velocity_latency_s: auto     # the .pos's velocities lag its positions (docs/logs.md)
initial:
  level_s: 10                  # the car is at rest for the first ~37 s
  yaw_deg: first_course       # the course of its first 2 m driven (-4.48 deg; the batch: -5.2 +- 0.9 at rest)
  sigma_pos_m: [0.05, 0.05, 0.1]
  sigma_vel_m_s: [0.05, 0.05, 0.05]
  sigma_att_deg: [2, 2, 10]
