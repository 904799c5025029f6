# Accuracy baselines of suite 'regression' (each block's first seed), written by seanav-bench --suite regression --update-baselines; checked by tests/bench/baselines_test.cc, where the absolute bounds live.
relative_tolerance: 0.05
cases:
  coastal/industrial/realistic/seed0/eskf:
    att_rms_deg: 1.1549404396303102
    h_p95_m: 0.700177388370336
    h_rms_m: 0.40285168838108
    nees_pos: 3.0500298885504593
    pos3d_rms_m: 0.6757193845874364
    vel_rms_m_s: 0.03657200700212602
    yaw_rms_deg: 1.1531872866554382
  harbour/industrial/matched/seed0/eskf:
    att_rms_deg: 0.712582681618006
    h_p95_m: 0.6250341934422882
    h_rms_m: 0.37277930908357315
    nees_pos: 2.8603348422570907
    pos3d_rms_m: 0.6696918232338536
    vel_rms_m_s: 0.030974899722691292
    yaw_rms_deg: 0.711718603510545
  harbour/industrial/matched/seed0/rts:
    att_rms_deg: 0.12872026158437777
    h_p95_m: 0.4170801504348672
    h_rms_m: 0.2509155581569352
    nees_pos: 3.5114002692677326
    pos3d_rms_m: 0.4269657065431954
    vel_rms_m_s: 0.013216323229045122
    yaw_rms_deg: 0.1285226425306253
  trawler/industrial/realistic/seed0/eskf:
    att_rms_deg: 1.043256380249693
    h_p95_m: 0.9349913014921666
    h_rms_m: 0.5522501729111857
    nees_pos: 2.458838200822936
    pos3d_rms_m: 0.9915485019844821
    vel_rms_m_s: 0.04136199284722784
    yaw_rms_deg: 1.0425093259159228
  trawler/industrial/realistic/seed0/rts:
    att_rms_deg: 0.6573306223240994
    h_p95_m: 0.6007444991811136
    h_rms_m: 0.37079573024193624
    nees_pos: 3.0646329271666097
    pos3d_rms_m: 0.6776795083477789
    vel_rms_m_s: 0.01874008459305115
    yaw_rms_deg: 0.6572318086853438
