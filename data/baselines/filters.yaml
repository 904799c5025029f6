# Filter, smoother and bound accuracy baselines, fixed seed 0, written by tests/solvers/regression_test.cc with SEANAV_UPDATE_BASELINES=1. Absolute bounds live in the test.
relative_tolerance: 0.05
cases:
  paper_straight/paper_ekf/seed0:
    d_rms_m: 0.6218861082269949
    h_p95_m: 2.131034434447843
    h_rms_m: 1.3956206268940794
    nees_pos: 2.6141384351796177
    vel_rms_m_s: 0.16164839440078108
    yaw_rms_deg: 1.2023422785146671
  paper_straight/eskf/seed0:
    d_rms_m: 0.6218855029946074
    h_p95_m: 2.130951848728019
    h_rms_m: 1.3954940955530568
    nees_pos: 2.613834726652963
    vel_rms_m_s: 0.16162911855269418
    yaw_rms_deg: 1.201962187468782
  paper_straight/rts/seed0:
    d_rms_m: 0.27611668160792346
    h_p95_m: 1.006601639841541
    h_rms_m: 0.5460565259510731
    nees_pos: 2.387234853451966
    vel_rms_m_s: 0.03066741463316053
    yaw_rms_deg: 0.9522999036809363
  paper_turn/paper_ekf/seed0:
    d_rms_m: 0.9719624111753641
    h_p95_m: 2.6421611340873032
    h_rms_m: 1.580810137177438
    nees_pos: 3.6784183503370995
    vel_rms_m_s: 0.19302899424698983
    yaw_rms_deg: 1.9349687747179285
  paper_turn/eskf/seed0:
    d_rms_m: 0.9719396033357202
    h_p95_m: 2.642043189632429
    h_rms_m: 1.5807401400376535
    nees_pos: 3.678202331420877
    vel_rms_m_s: 0.19300617374974136
    yaw_rms_deg: 1.9347652996491769
  paper_turn/rts/seed0:
    d_rms_m: 0.6504361362190308
    h_p95_m: 0.6147450672786133
    h_rms_m: 0.47325217166241706
    nees_pos: 4.749285110052167
    vel_rms_m_s: 0.03487263260912562
    yaw_rms_deg: 0.28329927418038453
  harbour/eskf/seed0:
    d_rms_m: 0.5563476651637947
    h_p95_m: 0.6250341934422882
    h_rms_m: 0.3727793088537195
    nees_pos: 2.8603348387302643
    vel_rms_m_s: 0.03097489972044152
    yaw_rms_deg: 0.7117186035209456
  harbour/rts/seed0:
    d_rms_m: 0.345457808237272
    h_p95_m: 0.4170801509085009
    h_rms_m: 0.2509155577546548
    nees_pos: 3.511400263757503
    vel_rms_m_s: 0.013216323228355663
    yaw_rms_deg: 0.12852264256428617
  coastal/eskf/seed0:
    d_rms_m: 0.5020791336781332
    h_p95_m: 0.649281197808172
    h_rms_m: 0.40085256837544625
    nees_pos: 2.954968607979092
    vel_rms_m_s: 0.029446855975434828
    yaw_rms_deg: 0.7880814045327565
  coastal/rts/seed0:
    d_rms_m: 0.2587638044935001
    h_p95_m: 0.4546880018108331
    h_rms_m: 0.2624133192547069
    nees_pos: 3.1767496107652535
    vel_rms_m_s: 0.01251474960962897
    yaw_rms_deg: 0.18907096217354455
  coastal/window/seed0:
    d_rms_m: 0.3698848328353004
    h_p95_m: 0.5548231687984057
    h_rms_m: 0.32018798292683864
    nees_pos: 2.8374555090561544
    vel_rms_m_s: 0.017770359030253972
    yaw_rms_deg: 0.7434307708533988
  coastal/batch/seed0:
    d_rms_m: 0.2637043620244539
    h_p95_m: 0.4550516404859814
    h_rms_m: 0.2647420740541427
    nees_pos: 3.2587852615983284
    vel_rms_m_s: 0.012508406120986918
    yaw_rms_deg: 0.1878439561539299
  coastal/crlb/seed0:
    filtering_h_rms_m: 0.3918473815852903
    filtering_yaw_rms_deg: 0.6792962079719832
    h_rms_m: 0.24520209450085595
    lag_h_rms_m: 0.31585536050549606
    lag_yaw_rms_deg: 0.6352863738663188
    yaw_rms_deg: 0.21884470867101885
  coastal-realistic/eskf/seed0:
    d_rms_m: 0.5425008791472755
    h_p95_m: 0.700177388370336
    h_rms_m: 0.40285168838453045
    nees_pos: 3.05002988858795
    vel_rms_m_s: 0.03657200700214095
    yaw_rms_deg: 1.1531872866552653
  trawler-realistic/eskf/seed0:
    d_rms_m: 0.8235218153069258
    h_p95_m: 0.9349913015599542
    h_rms_m: 0.5522501722266333
    nees_pos: 2.4588381995210247
    vel_rms_m_s: 0.04136199284176297
    yaw_rms_deg: 1.0425093259226799
  trawler-realistic/rts/seed0:
    d_rms_m: 0.5672389661975894
    h_p95_m: 0.600744500878679
    h_rms_m: 0.37079572946764017
    nees_pos: 3.0646329307317397
    vel_rms_m_s: 0.018740084594979375
    yaw_rms_deg: 0.6572318086903223
