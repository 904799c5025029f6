seanav_add_test(solvers_eskf_test SOURCES eskf_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
seanav_add_test(solvers_rts_test SOURCES rts_test.cc DEPS seanav::solvers seanav::sim seanav::eval)
seanav_add_test(solvers_acceptance_test SOURCES acceptance_test.cc DEPS seanav::solvers seanav::sim seanav::eval LABELS acceptance)
seanav_add_test(solvers_regression_test SOURCES regression_test.cc DEPS seanav::solvers seanav::sim seanav::eval yaml-cpp LABELS regression)
