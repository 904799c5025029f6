# Filter accuracy baselines, fixed seed 0, written by tests/solvers/regression_test.cc with SEANAV_UPDATE_BASELINES=1. Absolute bounds live in the test.
relative_tolerance: 0.05
cases:
  paper_straight/paper_ekf/seed0:
    d_rms_m: 0.6218861082225184
    h_p95_m: 2.131034434447843
    h_rms_m: 1.3956206268944853
    nees_pos: 2.6141384351657777
    vel_rms_m_s: 0.16164839440078127
    yaw_rms_deg: 1.2023422785146574
  paper_straight/eskf/seed0:
    d_rms_m: 0.6218855029946074
    h_p95_m: 2.130951848728019
    h_rms_m: 1.3954940955530568
    nees_pos: 2.6138347266529665
    vel_rms_m_s: 0.16162911855269346
    yaw_rms_deg: 1.2019621874687807
  paper_straight/rts/seed0:
    d_rms_m: 0.27611668160792346
    h_p95_m: 1.006601639841541
    h_rms_m: 0.5460565259510731
    nees_pos: 2.387234853451979
    vel_rms_m_s: 0.03066741463316074
    yaw_rms_deg: 0.9522999036809299
  paper_turn/paper_ekf/seed0:
    d_rms_m: 0.9719624111753641
    h_p95_m: 2.6421611340873032
    h_rms_m: 1.580810137177438
    nees_pos: 3.6784183503370973
    vel_rms_m_s: 0.1930289942469892
    yaw_rms_deg: 1.9349687747179403
  paper_turn/eskf/seed0:
    d_rms_m: 0.9719396033357202
    h_p95_m: 2.642043189632429
    h_rms_m: 1.5807401400376535
    nees_pos: 3.6782023314208767
    vel_rms_m_s: 0.19300617374974294
    yaw_rms_deg: 1.9347652996491296
  paper_turn/rts/seed0:
    d_rms_m: 0.6504361362190308
    h_p95_m: 0.6147450672786133
    h_rms_m: 0.47325217166241706
    nees_pos: 4.74928511005217
    vel_rms_m_s: 0.034872632609129976
    yaw_rms_deg: 0.2832992741803436
  harbour/eskf/seed0:
    d_rms_m: 0.5563476653560372
    h_p95_m: 0.6250341961417415
    h_rms_m: 0.37277930912937834
    nees_pos: 2.8603348424162323
    vel_rms_m_s: 0.030974899714179875
    yaw_rms_deg: 0.7117186035161814
  harbour/rts/seed0:
    d_rms_m: 0.34545780864364045
    h_p95_m: 0.41708015123916387
    h_rms_m: 0.2509155590002424
    nees_pos: 3.5114002868991196
    vel_rms_m_s: 0.013216323235039419
    yaw_rms_deg: 0.12852264257828305
  coastal/eskf/seed0:
    d_rms_m: 0.5020791334172273
    h_p95_m: 0.6492811972025332
    h_rms_m: 0.4008525679406819
    nees_pos: 2.954968601909948
    vel_rms_m_s: 0.02944685600576216
    yaw_rms_deg: 0.7880814032435173
  coastal/rts/seed0:
    d_rms_m: 0.25876380351331724
    h_p95_m: 0.4546880017874789
    h_rms_m: 0.2624133194763183
    nees_pos: 3.1767496065567635
    vel_rms_m_s: 0.012514749601865853
    yaw_rms_deg: 0.1890709560072384
  coastal-realistic/eskf/seed0:
    d_rms_m: 0.5425008793927368
    h_p95_m: 0.7001773902592672
    h_rms_m: 0.40285168826877266
    nees_pos: 3.0500298885012245
    vel_rms_m_s: 0.03657200703329124
    yaw_rms_deg: 1.1531872876353695
  trawler-realistic/eskf/seed0:
    d_rms_m: 0.8235218146813359
    h_p95_m: 0.9349913015599542
    h_rms_m: 0.5522501723681287
    nees_pos: 2.458838198852122
    vel_rms_m_s: 0.041361992842335965
    yaw_rms_deg: 1.0425093259480511
  trawler-realistic/rts/seed0:
    d_rms_m: 0.5672389674746245
    h_p95_m: 0.6007445006008336
    h_rms_m: 0.3707957304495588
    nees_pos: 3.0646329464457764
    vel_rms_m_s: 0.01874008459622917
    yaw_rms_deg: 0.6572318086714091
