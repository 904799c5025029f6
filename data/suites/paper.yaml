# The paper's two manoeuvres: INS alone, GPS alone and the paper's INS+GPS EKF (with the
# project's eskf and rts beside them), on the paper's sensor error model and on matched sensors.
name: paper
description: >-
  The paper's straight run and turn: ins, gnss, paper_ekf, eskf and rts, 20 seeds, matched and
  realistic (the paper's error model) sensors.
scenarios: [paper_straight, paper_turn]
grades: [industrial]
models: [matched, realistic]
estimators: [ins, gnss, paper_ekf, eskf, rts]
seeds: 20
bound: false
