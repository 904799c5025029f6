# Accuracy regression beyond the default suite (data/baselines/regression.yaml): the harbour's
# filters, and realistic sensors with honest noise and re-acquisition on the trawler's outages.
name: regression
description: >-
  Baseline cases beyond the default suite: harbour (matched), coastal and trawler (realistic).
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
