# Accuracy regression beyond the default suite (data/baselines/regression.yaml): the harbour's
# filters, realistic sensors with honest noise and re-acquisition on the trawler's outages, and
# coastal with 3% of its fixes off by 30-100 m (the gated filter and the batch's Huber loss;
# data/suites/outliers.yaml measures them against the clean run over 20 seeds).
name: regression
description: >-
  Baseline cases beyond the default suite: harbour (matched), coastal and trawler (realistic),
  coastal with 30-100 m GNSS outliers (realistic).
grades: [industrial]
seeds: 1
bound: false
blocks:
  - scenarios: [harbour]
    models: [matched]
    estimators: [eskf, rts]
  - scenarios: [coastal]
    models: [realistic]
    estimators: [eskf]
  - scenarios: [trawler]
    models: [realistic]
    estimators: [eskf, rts]
  - scenarios: [coastal_outliers_30_100]
    models: [realistic]
    estimators:
      - eskf
      - batch-huber: {estimator: batch, options: {loss: huber}}
