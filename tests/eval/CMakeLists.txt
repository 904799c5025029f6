seanav_add_test(eval_metrics_test SOURCES metrics_test.cc DEPS seanav::eval seanav_geographiclib)
seanav_add_test(eval_allan_test SOURCES allan_test.cc DEPS seanav::eval seanav::sim)
seanav_add_test(eval_tum_errors_test SOURCES tum_errors_test.cc DEPS seanav::eval seanav::sim seanav::solvers)
seanav_add_test(eval_dropped_test SOURCES dropped_test.cc DEPS seanav::eval seanav::sim seanav::solvers)
