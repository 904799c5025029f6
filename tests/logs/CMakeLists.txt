seanav_add_test(logs_rtklib_pos_test SOURCES rtklib_pos_test.cc DEPS seanav::logs)
seanav_add_test(logs_rtklib_tag_test SOURCES rtklib_tag_test.cc DEPS seanav::logs)
seanav_add_test(logs_imu_csv_test SOURCES imu_csv_test.cc DEPS seanav::logs)
seanav_add_test(logs_import_test SOURCES import_test.cc DEPS seanav::logs)
