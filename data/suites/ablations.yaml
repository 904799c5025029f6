# Ablations as suite switches: each entry is an estimator under a label with its own options,
# compared on the same data sets (seanav-bench compare, or the report's rows side by side).
#  - first-order (the paper's) against second-order covariance propagation in the filter;
#  - window length of the fixed-lag smoother;
#  - robust loss on or off in the smoothers (on a voyage with GNSS outliers);
#  - Earth rotation in the preintegration on or off;
#  - matched or realistic sensors: the `models` axis.
name: ablations
description: >-
  eskf with first- and second-order propagation, window with 5/10/30 s lags, batch with and
  without a Huber loss and without Earth rotation in the preintegration; coastal and trawler_big_outliers, matched and realistic sensors.
scenarios: [coastal, trawler_big_outliers]
grades: [industrial]
models: [matched, realistic]
seeds: 6
bound: true
estimators:
  - eskf
  - eskf-first-order: {estimator: eskf, options: {second_order: false}}
  - window
  - window-5s: {estimator: window, options: {window: 5}}
  - window-30s: {estimator: window, options: {window: 30}}
  - batch
  - batch-huber: {estimator: batch, options: {loss: huber}}
  - batch-no-earth-rotation: {estimator: batch, options: {earth_rotation: false}}
