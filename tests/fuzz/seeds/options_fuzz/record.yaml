# seanav-run: the estimator and every option it ran with.
estimator: eskf
dataset: /tmp/ds
version: seanav 0.1.0
options:
  reacquire_after: 3
  reacquire_span: 10
  updates: true
  second_order: true
