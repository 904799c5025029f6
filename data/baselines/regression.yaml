# Accuracy baselines of suite 'regression' (each block's first seed), written by seanav-bench --suite regression --update-baselines; checked by tests/bench/baselines_test.cc, where the absolute bounds live.
relative_tolerance: 0.05
cases:
  coastal/industrial/realistic/seed0/eskf:
    att_rms_deg: 0.712237173896319
    h_p95_m: 0.678401696336667
    h_rms_m: 0.4017207935082282
    nees_pos: 2.9772059133255007
    pos3d_rms_m: 0.6501030653327379
    vel_rms_m_s: 0.03475794508106265
    yaw_rms_deg: 0.7098658419394379
  coastal_outliers_30_100/industrial/realistic/seed0/batch-huber:
    att_rms_deg: 0.3436005150847269
    h_p95_m: 0.39970649070504144
    h_rms_m: 0.24383642449430298
    nees_pos: 2.5882903940957274
    pos3d_rms_m: 0.35174817268233977
    vel_rms_m_s: 0.015065790236239978
    yaw_rms_deg: 0.3390890187338923
  coastal_outliers_30_100/industrial/realistic/seed0/eskf:
    att_rms_deg: 0.7145524681508187
    h_p95_m: 0.6732539160610829
    h_rms_m: 0.40220982725835847
    nees_pos: 2.9297462502660414
    pos3d_rms_m: 0.6516993541317582
    vel_rms_m_s: 0.03475171123638803
    yaw_rms_deg: 0.7121716863296051
  harbour/industrial/matched/seed0/eskf:
    att_rms_deg: 0.8627274014055858
    h_p95_m: 0.6011246152696769
    h_rms_m: 0.365914955384639
    nees_pos: 2.843741644248726
    pos3d_rms_m: 0.6689991010956577
    vel_rms_m_s: 0.03030228558331188
    yaw_rms_deg: 0.8620380666354724
  harbour/industrial/matched/seed0/rts:
    att_rms_deg: 0.07198143380369139
    h_p95_m: 0.40829572468056324
    h_rms_m: 0.23965721242874496
    nees_pos: 3.425426271419793
    pos3d_rms_m: 0.41607794665583575
    vel_rms_m_s: 0.012263502295626087
    yaw_rms_deg: 0.07164365868301655
  trawler/industrial/realistic/seed0/eskf:
    att_rms_deg: 1.0385336670932388
    h_p95_m: 0.9315448918469121
    h_rms_m: 0.5898189740292005
    nees_pos: 2.4689799165706128
    pos3d_rms_m: 0.9508166684974537
    vel_rms_m_s: 0.041220013376654055
    yaw_rms_deg: 1.0378570516608951
  trawler/industrial/realistic/seed0/rts:
    att_rms_deg: 0.6515754846448539
    h_p95_m: 0.6751065618035713
    h_rms_m: 0.40214606953262116
    nees_pos: 2.818655603687537
    pos3d_rms_m: 0.5928012808532922
    vel_rms_m_s: 0.018902702588771587
    yaw_rms_deg: 0.651399249799745
