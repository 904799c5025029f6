seanav_add_test(logs_rtklib_pos_test SOURCES rtklib_pos_test.cc DEPS seanav::logs)
