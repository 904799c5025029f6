# GNSS outliers against the clean run (issue 14, "Faults"): the same voyage and seeds with 3% of
# the fixes off by 30-100 m and by 5-15 m. The outlier scenarios draw every other error as
# coastal does (seed_name: coastal), so each seed pairs with coastal's:
#   seanav-bench compare bench/outliers bench/outliers --ratio \
#     --scenario coastal=coastal_outliers_30_100
# gives the mean over seeds of RMS_outliers / RMS_clean per estimator, with its standard error
# and 95% interval. eskf and window gate (gate_probability 0.999), rts smooths eskf's gated run,
# batch has no gate and takes the Huber loss (loss_scale 3 sigma, the default scale).
name: outliers
description: >-
  coastal, realistic industrial sensors, 20 seeds: clean, 3% outliers of 30-100 m and of 5-15 m;
  eskf, rts, window (gated) and batch with a Huber loss.
scenarios: [coastal, coastal_outliers_30_100, coastal_outliers_5_15]
grades: [industrial]
models: [realistic]
estimators:
  - eskf
  - rts
  - window
  - batch-huber: {estimator: batch, options: {loss: huber}}
seeds: 20
bound: false
