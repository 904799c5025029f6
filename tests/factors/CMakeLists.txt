seanav_add_test(factors_so3_manifold_test SOURCES so3_manifold_test.cc DEPS seanav::factors)
seanav_add_test(factors_imu_factor_test SOURCES imu_factor_test.cc DEPS seanav::factors)
seanav_add_test(factors_prior_factor_test SOURCES prior_factor_test.cc DEPS seanav::factors)
seanav_add_test(factors_marginalization_factor_test SOURCES marginalization_factor_test.cc DEPS seanav::factors)
