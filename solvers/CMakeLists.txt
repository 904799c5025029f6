# seanav::solvers: estimators (filters, smoothers) behind one interface. The factor-graph
# smoothers (src/smoothers/) use Ceres through seanav::factors; the filters and rts do not.
seanav_add_library(solvers
  SOURCES
    src/aiding.cc
    src/alignment.cc
    src/dense_output.cc
    src/common_options.cc
    src/estimator.cc
    src/estimators/eskf.cc
    src/estimators/filter_estimator.cc
    src/estimators/gnss.cc
    src/estimators/ins.cc
    src/estimators/paper_ekf.cc
    src/estimators/rts.cc
    src/estimators/smoothers.cc
    src/filter/filter.cc
    src/filter/filter_options.cc
    src/filter/reacquisition.cc
    src/filter/run_filter.cc
    src/options.cc
    src/schedule.cc
    src/smoothers/batch.cc
    src/smoothers/chain.cc
    src/smoothers/crlb.cc
    src/smoothers/marginalization.cc
    src/smoothers/smoother_options.cc
    src/smoothers/window.cc
  PUBLIC_DEPS seanav::core
  # Private: no public header of solvers includes factors or Ceres, so a program that uses the
  # filters is compiled without Ceres' headers and flags (static archives still link it).
  PRIVATE_DEPS seanav::factors $<BUILD_INTERFACE:Boost::headers>)
