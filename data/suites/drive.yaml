# The shared drive log (../shared/data/rtklibexplorer_drive/: a car, consumer MEMS IMU, RTK GNSS;
# not ours, never committed) on its author's own outage schedule, the one his open-source
# filter (rtklibexplorer/GNSS_IMU) uses for this log: 15 s outages every 45 s, from 40 s after
# the first fix to 30 s before the last (11 outages), each scored against the withheld
# RTK-fixed (Q = 1) positions. Every estimator with its defaults and the shipped import config
# (data/logs/rtklibexplorer_drive/import.yaml). Skipped, saying so, where the log is absent;
# seanav-bench --suite drive --log-dir DIR reads it from elsewhere. About two minutes on 2 cores.
name: drive
description: >-
  The shared rtklibexplorer drive log (car, consumer IMU, RTK GNSS): every estimator with all
  fixes and on the log author's 11-outage schedule (15 s every 45 s), scored on the withheld
  RTK-fixed positions.
estimators: [ins, gnss, paper_ekf, eskf, rts, window, batch]
logs:
  - config: rtklibexplorer_drive
    outages: {start_s: 40, length_s: 15, spacing_s: 45, end_margin_s: 30}
    score_quality: [1]
    yaw_reference: {label: batch, from_s: 60, within_deg: 2}
