seanav_add_test(solvers_eskf_test SOURCES eskf_test.cc DEPS seanav::solvers)
seanav_add_test(solvers_rts_test SOURCES rts_test.cc DEPS seanav::solvers)
