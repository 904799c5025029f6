# The default benchmark (seanav-bench with no arguments): every estimator on the paper's two
# manoeuvres, a coastal passage and an open-sea voyage with GNSS outages, on identical
# simulated data, with the Cramer-Rao bound beside them. About two minutes on 2 cores.
name: default
description: >-
  Every estimator on paper_straight, paper_turn, coastal (8 seeds) and open_sea_outages
  (4 seeds), industrial IMU, model-matched sensors, with the Cramer-Rao bound.
grades: [industrial]
models: [matched]
estimators: [ins, gnss, paper_ekf, eskf, rts, window, batch]
bound: true
blocks:
  - scenarios: [paper_straight, paper_turn, coastal]
    seeds: 8
  - scenarios: [open_sea_outages]
    seeds: 4
