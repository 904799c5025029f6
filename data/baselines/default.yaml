# Accuracy baselines of suite 'default' (each block's first seed), written by seanav-bench --suite default --update-baselines; checked by tests/bench/baselines_test.cc, where the absolute bounds live.
relative_tolerance: 0.05
cases:
  coastal/industrial/matched/seed0/batch:
    att_rms_deg: 0.1881894768142648
    h_p95_m: 0.4550516404445919
    h_rms_m: 0.264742074046537
    nees_pos: 3.258785260515584
    pos3d_rms_m: 0.37366877889518496
    vel_rms_m_s: 0.012508406121031993
    yaw_rms_deg: 0.18784395691482136
  coastal/industrial/matched/seed0/crlb:
    F_h_rms_m: 0.391847381590733
    F_yaw_rms_deg: 0.6792962080735111
    L_h_rms_m: 0.315855360509188
    L_yaw_rms_deg: 0.6352863739316206
    S_h_rms_m: 0.24520209449616082
    S_yaw_rms_deg: 0.21884470866335165
  coastal/industrial/matched/seed0/eskf:
    att_rms_deg: 0.7888336856206559
    h_p95_m: 0.649281197808172
    h_rms_m: 0.40085256863374424
    nees_pos: 2.954968609410615
    pos3d_rms_m: 0.6424688614267852
    vel_rms_m_s: 0.029446855971302557
    yaw_rms_deg: 0.7880814046336849
  coastal/industrial/matched/seed0/gnss:
    h_p95_m: 3.6696016157381206
    h_rms_m: 2.1261087735063895
    nees_pos: 3.052264775522599
    pos3d_rms_m: 3.7295264349996113
    vel_rms_m_s: 0.16817474780986366
  coastal/industrial/matched/seed0/ins:
    att_rms_deg: 7.323344823771917
    h_p95_m: 205796.51132669143
    h_rms_m: 94961.11509450244
    nees_pos: 0.6499606362454696
    pos3d_rms_m: 95011.36069108495
    vel_rms_m_s: 172.72451241145643
    yaw_rms_deg: 7.190735411098323
  coastal/industrial/matched/seed0/paper_ekf:
    att_rms_deg: 1.0814751896749735
    h_p95_m: 2.3156457262406756
    h_rms_m: 1.342938891069873
    nees_pos: 69.92211677373675
    pos3d_rms_m: 5.178966294721782
    vel_rms_m_s: 0.12430700883890632
    yaw_rms_deg: 1.0795877895621808
  coastal/industrial/matched/seed0/rts:
    att_rms_deg: 0.18941704631925943
    h_p95_m: 0.4546880063298217
    h_rms_m: 0.2624133196664228
    nees_pos: 3.1767496126481434
    pos3d_rms_m: 0.36853691331378274
    vel_rms_m_s: 0.012514749595872772
    yaw_rms_deg: 0.18907096234091397
  coastal/industrial/matched/seed0/window:
    att_rms_deg: 0.7438444044340298
    h_p95_m: 0.5548233570400338
    h_rms_m: 0.320187981145306
    nees_pos: 2.8374555747324033
    pos3d_rms_m: 0.48921891949872626
    vel_rms_m_s: 0.017770358893289102
    yaw_rms_deg: 0.7434308586355471
  coastal/industrial/matched/seed0/window/online:
    att_rms_deg: 0.7761988268153266
    h_p95_m: 0.6492013107326564
    h_rms_m: 0.4007682885550441
    nees_pos: 2.9544676070453004
    pos3d_rms_m: 0.6423950148119715
    vel_rms_m_s: 0.029433512904164957
    yaw_rms_deg: 0.7754481093511856
  open_sea_outages/industrial/matched/seed0/batch:
    att_rms_deg: 0.08763202916191655
    h_p95_m: 0.4462987228796894
    h_rms_m: 0.2492428531714288
    nees_pos: 2.9619507883739966
    pos3d_rms_m: 0.3558265174821138
    vel_rms_m_s: 0.012803264139408197
    yaw_rms_deg: 0.08570610605857856
  open_sea_outages/industrial/matched/seed0/crlb:
    F_h_rms_m: 0.39171171912486974
    F_yaw_rms_deg: 0.29713457485664413
    L_h_rms_m: 0.3156262049286119
    L_yaw_rms_deg: 0.2806605656917742
    S_h_rms_m: 0.24519824137585486
    S_yaw_rms_deg: 0.12268650295854858
  open_sea_outages/industrial/matched/seed0/eskf:
    att_rms_deg: 0.27292371387682235
    h_p95_m: 0.6975938610474958
    h_rms_m: 0.4055652069291225
    nees_pos: 3.2377410245307123
    pos3d_rms_m: 0.661091730176851
    vel_rms_m_s: 0.029006401781181003
    yaw_rms_deg: 0.2709034773560166
  open_sea_outages/industrial/matched/seed0/gnss:
    h_p95_m: 3.609168911883724
    h_rms_m: 2.111052355682637
    nees_pos: 2.9810966090830284
    pos3d_rms_m: 3.668820428482128
    vel_rms_m_s: 0.3622906168501558
  open_sea_outages/industrial/matched/seed0/ins:
    att_rms_deg: 30.046325720535467
    h_p95_m: 2814332.4169886657
    h_rms_m: 2188360.694214523
    nees_pos: 8.66791881337365
    pos3d_rms_m: 22181173.39791325
    vel_rms_m_s: 13908.352554459634
    yaw_rms_deg: 29.08653890292261
  open_sea_outages/industrial/matched/seed0/paper_ekf:
    att_rms_deg: 2.102408373282413
    h_p95_m: 3.018404508776728
    h_rms_m: 2.1182009051126576
    nees_pos: 184.00114091054925
    pos3d_rms_m: 8.26629058961481
    vel_rms_m_s: 0.110081362506357
    yaw_rms_deg: 2.1015814622165063
  open_sea_outages/industrial/matched/seed0/rts:
    att_rms_deg: 0.08577182967013919
    h_p95_m: 0.4440623891414686
    h_rms_m: 0.24931241582468106
    nees_pos: 2.982621603046674
    pos3d_rms_m: 0.3578717784775616
    vel_rms_m_s: 0.012808540851005893
    yaw_rms_deg: 0.08382455849083065
  open_sea_outages/industrial/matched/seed0/window:
    att_rms_deg: 0.23288489093266512
    h_p95_m: 0.5699265671739704
    h_rms_m: 0.32987456592349806
    nees_pos: 3.2700459293745494
    pos3d_rms_m: 0.5420776824356466
    vel_rms_m_s: 0.01832301895016032
    yaw_rms_deg: 0.2313303101459422
  open_sea_outages/industrial/matched/seed0/window/online:
    att_rms_deg: 0.2735424858886283
    h_p95_m: 0.6975422821976069
    h_rms_m: 0.4050139128806012
    nees_pos: 3.2343068478622956
    pos3d_rms_m: 0.6612840885903275
    vel_rms_m_s: 0.028998468009026314
    yaw_rms_deg: 0.27151752772163934
  paper_straight/industrial/matched/seed0/batch:
    att_rms_deg: 0.8758842857693232
    h_p95_m: 1.0069520022809682
    h_rms_m: 0.5444619722519567
    nees_pos: 2.3678550659923396
    pos3d_rms_m: 0.6091572576021239
    vel_rms_m_s: 0.030585725469005037
    yaw_rms_deg: 0.8741153065922576
  paper_straight/industrial/matched/seed0/crlb:
    F_h_rms_m: 1.4588952727646445
    F_yaw_rms_deg: 1.9949854769192887
    L_h_rms_m: 0.732327683566719
    L_yaw_rms_deg: 1.9921020078749496
    S_h_rms_m: 0.5682020575606668
    S_yaw_rms_deg: 1.9735676599561103
  paper_straight/industrial/matched/seed0/eskf:
    att_rms_deg: 1.2089906967854513
    h_p95_m: 2.1309518487313834
    h_rms_m: 1.3954940955519717
    nees_pos: 2.613834726649772
    pos3d_rms_m: 1.5277910032314685
    vel_rms_m_s: 0.16162911855297268
    yaw_rms_deg: 1.201962187465518
  paper_straight/industrial/matched/seed0/gnss:
    h_p95_m: 6.4000770677417
    h_rms_m: 3.656577615090404
    nees_pos: 3.07810834654696
    pos3d_rms_m: 4.386134649770628
  paper_straight/industrial/matched/seed0/ins:
    att_rms_deg: 1.4135967528889692
    h_p95_m: 1275.688288400461
    h_rms_m: 646.0180989807224
    nees_pos: 1.1955849982173463
    pos3d_rms_m: 646.0602479302096
    vel_rms_m_s: 8.83968433685478
    yaw_rms_deg: 1.338614008322831
  paper_straight/industrial/matched/seed0/paper_ekf:
    att_rms_deg: 1.2093691583071335
    h_p95_m: 2.131034434447843
    h_rms_m: 1.3956206268927953
    nees_pos: 2.614138435176946
    pos3d_rms_m: 1.527906824977941
    vel_rms_m_s: 0.16164839440106007
    yaw_rms_deg: 1.2023422785114408
  paper_straight/industrial/matched/seed0/rts:
    att_rms_deg: 0.9539219549077744
    h_p95_m: 1.006601639841541
    h_rms_m: 0.5460565259510219
    nees_pos: 2.387234853450933
    pos3d_rms_m: 0.6118971738746459
    vel_rms_m_s: 0.03066741463322843
    yaw_rms_deg: 0.9522999036761327
  paper_straight/industrial/matched/seed0/window:
    att_rms_deg: 1.1453265748966286
    h_p95_m: 1.1586158910350544
    h_rms_m: 0.7048939703006851
    nees_pos: 2.5451604726516783
    pos3d_rms_m: 0.8211971571270706
    vel_rms_m_s: 0.0743343685137455
    yaw_rms_deg: 1.1433852929597712
  paper_straight/industrial/matched/seed0/window/online:
    att_rms_deg: 1.181322546823281
    h_p95_m: 2.1309424836351205
    h_rms_m: 1.3949531702274014
    nees_pos: 2.6302989659552676
    pos3d_rms_m: 1.5297575167606972
    vel_rms_m_s: 0.16157417103801772
    yaw_rms_deg: 1.1741246790868725
  paper_turn/industrial/matched/seed0/batch:
    att_rms_deg: 0.21128698340937244
    h_p95_m: 0.6193399517485746
    h_rms_m: 0.4702883065677867
    nees_pos: 4.755411335879123
    pos3d_rms_m: 0.8028287507929793
    vel_rms_m_s: 0.034029946602884574
    yaw_rms_deg: 0.21074986302629503
  paper_turn/industrial/matched/seed0/crlb:
    F_h_rms_m: 1.5334367753498022
    F_yaw_rms_deg: 1.6417988894517896
    L_h_rms_m: 0.7495974936970818
    L_yaw_rms_deg: 1.582144022387788
    S_h_rms_m: 0.605257116095559
    S_yaw_rms_deg: 0.9722732183438183
  paper_turn/industrial/matched/seed0/eskf:
    att_rms_deg: 1.9367077277958034
    h_p95_m: 2.6420431896823735
    h_rms_m: 1.580740140037688
    nees_pos: 3.6782023314221366
    pos3d_rms_m: 1.855641663376567
    vel_rms_m_s: 0.19300617374969978
    yaw_rms_deg: 1.9347652996471965
  paper_turn/industrial/matched/seed0/gnss:
    h_p95_m: 6.097854513782983
    h_rms_m: 3.5157638063027803
    nees_pos: 2.9945106217145105
    pos3d_rms_m: 4.326163587488997
  paper_turn/industrial/matched/seed0/ins:
    att_rms_deg: 1.736010205644763
    h_p95_m: 407.3969704630369
    h_rms_m: 197.2061182334939
    nees_pos: 0.6281465673802288
    pos3d_rms_m: 205.03332890024743
    vel_rms_m_s: 3.2540224804279183
    yaw_rms_deg: 1.7256855065047894
  paper_turn/industrial/matched/seed0/paper_ekf:
    att_rms_deg: 1.936910282525551
    h_p95_m: 2.6421611341372495
    h_rms_m: 1.580810137177405
    nees_pos: 3.6784183503410226
    pos3d_rms_m: 1.85571323715263
    vel_rms_m_s: 0.19302899424694553
    yaw_rms_deg: 1.9349687747160143
  paper_turn/industrial/matched/seed0/rts:
    att_rms_deg: 0.28379533884185965
    h_p95_m: 0.6147450672786133
    h_rms_m: 0.4732521716618105
    nees_pos: 4.7492851100491915
    pos3d_rms_m: 0.8043847246698981
    vel_rms_m_s: 0.03487263260909225
    yaw_rms_deg: 0.28329927417685863
  paper_turn/industrial/matched/seed0/window:
    att_rms_deg: 1.886696711997596
    h_p95_m: 1.0364557267642003
    h_rms_m: 0.6823641824056295
    nees_pos: 3.8665415091516757
    pos3d_rms_m: 0.9955325023028925
    vel_rms_m_s: 0.09022593319180132
    yaw_rms_deg: 1.8855813213850947
  paper_turn/industrial/matched/seed0/window/online:
    att_rms_deg: 1.93588350528
    h_p95_m: 2.6438997775314954
    h_rms_m: 1.578541911056721
    nees_pos: 3.6633928910222977
    pos3d_rms_m: 1.8529394786803428
    vel_rms_m_s: 0.19284656827047203
    yaw_rms_deg: 1.9339356431223753
