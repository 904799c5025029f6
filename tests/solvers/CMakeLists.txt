seanav_add_test(solvers_eskf_test SOURCES eskf_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
seanav_add_test(solvers_calibration_filter_test SOURCES calibration_filter_test.cc DEPS seanav::solvers seanav::sim)
seanav_add_test(solvers_calibration_batch_test SOURCES calibration_batch_test.cc DEPS seanav::solvers seanav::sim)
seanav_add_test(solvers_rts_test SOURCES rts_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
seanav_add_test(solvers_acceptance_test SOURCES acceptance_test.cc DEPS seanav::solvers seanav::sim seanav::eval LABELS acceptance)
seanav_add_test(solvers_measurement_kind_test SOURCES measurement_kind_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
seanav_add_test(solvers_options_test SOURCES options_test.cc DEPS seanav::solvers seanav::sim)
seanav_add_test(solvers_reacquisition_test SOURCES reacquisition_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
seanav_add_test(solvers_honest_noise_test SOURCES honest_noise_test.cc DEPS seanav::solvers seanav::sim)
# The smoother tests reach the smoothers' internals (src/smoothers/chain.h) and Ceres: seanav::factors
# is private to seanav::solvers.
seanav_add_test(solvers_smoother_test SOURCES smoother_test.cc DEPS seanav::solvers seanav::factors seanav::sim seanav::eval)
seanav_add_test(solvers_smoother_linear_chain_test SOURCES smoother_linear_chain_test.cc DEPS seanav::solvers seanav::factors)
seanav_add_test(solvers_alignment_test SOURCES alignment_test.cc DEPS seanav::solvers seanav::sim)
seanav_add_test(solvers_imu_gap_test SOURCES imu_gap_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
# Stationary updates and the non-holonomic constraint on simulated voyages (sea states 0-4, a parked car).
seanav_add_test(solvers_aiding_test SOURCES aiding_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
# The smoothers' dense output: continuous, and rts bridging an outage as batch (harbour).
seanav_add_test(solvers_dense_output_test SOURCES dense_output_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
seanav_add_test(solvers_measurement_calibration_test SOURCES measurement_calibration_test.cc
  DEPS seanav::solvers seanav::sim)
