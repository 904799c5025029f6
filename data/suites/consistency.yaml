# NEES and the Cramer-Rao bound over 50 seeds: is each estimator's covariance honest, and how
# close is its error to the bound? Model-matched sensors, where both mean something.
name: consistency
description: >-
  50 seeds of coastal and paper_turn, model-matched: NEES per block and RMS over the Cramer-Rao
  bound for eskf, rts, window and batch.
scenarios: [paper_turn, coastal]
grades: [industrial]
models: [matched]
estimators: [eskf, rts, window, batch]
seeds: 50
bound: true
