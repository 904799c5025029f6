# Filter accuracy baselines, fixed seed 0, written by tests/solvers/regression_test.cc with SEANAV_UPDATE_BASELINES=1. Absolute bounds live in the test.
relative_tolerance: 0.05
cases:
  paper_straight/paper_ekf/seed0:
    d_rms_m: 0.8606956535457669
    h_p95_m: 2.131024477979847
    h_rms_m: 1.4303892578786053
    nees_pos: 3.241892184645031
    vel_rms_m_s: 0.15563096573895197
    yaw_rms_deg: 1.6202243304522015
  paper_straight/eskf/seed0:
    d_rms_m: 0.8606591395197134
    h_p95_m: 2.130182858586635
    h_rms_m: 1.4302925591298792
    nees_pos: 3.2416036645473985
    vel_rms_m_s: 0.1556044109065112
    yaw_rms_deg: 1.619850256460663
  paper_straight/rts/seed0:
    d_rms_m: 0.27033891969608265
    h_p95_m: 1.050964488558365
    h_rms_m: 0.6748933263675446
    nees_pos: 3.4772891809398914
    vel_rms_m_s: 0.0247828087144844
    yaw_rms_deg: 1.7249088856841313
  paper_turn/paper_ekf/seed0:
    d_rms_m: 1.1606644606112013
    h_p95_m: 2.354062765968175
    h_rms_m: 1.2806295917109496
    nees_pos: 3.272775315493799
    vel_rms_m_s: 0.18517573814817453
    yaw_rms_deg: 0.9678091635908835
  paper_turn/eskf/seed0:
    d_rms_m: 1.1607171037403479
    h_p95_m: 2.3540408843402263
    h_rms_m: 1.2806138502557334
    nees_pos: 3.272981589941072
    vel_rms_m_s: 0.18516337876777725
    yaw_rms_deg: 0.9680127606914632
  paper_turn/rts/seed0:
    d_rms_m: 0.7180316479393587
    h_p95_m: 0.6808707053834496
    h_rms_m: 0.4618082973889724
    nees_pos: 5.714138304096829
    vel_rms_m_s: 0.03337596301626219
    yaw_rms_deg: 0.8772060250691252
  harbour/eskf/seed0:
    d_rms_m: 0.5563476653560372
    h_p95_m: 0.6250341961417415
    h_rms_m: 0.37277930912937834
    nees_pos: 2.8603348424162327
    vel_rms_m_s: 0.030974899714179913
    yaw_rms_deg: 0.7117186035162134
  harbour/rts/seed0:
    d_rms_m: 0.34545780864364045
    h_p95_m: 0.41708015123916387
    h_rms_m: 0.2509155590002424
    nees_pos: 3.511400286899118
    vel_rms_m_s: 0.013216323235039311
    yaw_rms_deg: 0.12852264257840318
  coastal/eskf/seed0:
    d_rms_m: 0.5020256836848298
    h_p95_m: 0.6504026387953143
    h_rms_m: 0.3984067734689302
    nees_pos: 2.9285771189342404
    vel_rms_m_s: 0.02958100796624094
    yaw_rms_deg: 1.1890589774620404
  coastal/rts/seed0:
    d_rms_m: 0.2583262792127695
    h_p95_m: 0.4546312805605099
    h_rms_m: 0.26246486028575794
    nees_pos: 3.1733988314089614
    vel_rms_m_s: 0.012489926943036252
    yaw_rms_deg: 0.27694673513604107
