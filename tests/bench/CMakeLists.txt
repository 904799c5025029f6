seanav_add_test(bench_suite_test SOURCES suite_test.cc DEPS seanav::bench yaml-cpp)
# The accuracy baselines of the default and regression suites (one ctest per run).
seanav_add_test(bench_baselines_test SOURCES baselines_test.cc DEPS seanav::bench LABELS regression)
# A suite's real logs on a parked log written by the test (the truth known without an estimator).
seanav_add_test(bench_real_logs_test SOURCES real_logs_test.cc DEPS seanav::bench)
