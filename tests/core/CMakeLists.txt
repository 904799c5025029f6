seanav_add_test(core_so3_test SOURCES so3_test.cc DEPS seanav::core)
seanav_add_test(core_earth_test SOURCES earth_test.cc DEPS seanav::core seanav_geographiclib)
# The templated maths with ceres::Jet: tests may use Ceres even though core must not.
seanav_add_test(core_jet_test SOURCES jet_test.cc DEPS seanav::core Ceres::ceres)
seanav_add_test(core_mechanization_test SOURCES mechanization_test.cc DEPS seanav::core)
seanav_add_test(core_earth_model_test SOURCES earth_model_test.cc DEPS seanav::core)
# The data set round trip uses simulated data sets (and their provenance record).
seanav_add_test(core_dataset_test SOURCES dataset_test.cc DEPS seanav::core seanav::sim)
seanav_add_test(core_gnss_measurement_test SOURCES gnss_measurement_test.cc DEPS seanav::core Ceres::ceres)
seanav_add_test(core_preintegration_test SOURCES preintegration_test.cc DEPS seanav::core)
seanav_add_test(core_preintegration_calibration_test SOURCES preintegration_calibration_test.cc DEPS seanav::core)
# Core's preintegration on the simulator's wave motion.
seanav_add_test(core_preintegration_waves_test SOURCES preintegration_waves_test.cc DEPS seanav::core seanav::sim)
seanav_add_test(core_state_test SOURCES state_test.cc DEPS seanav::core)
seanav_add_test(core_dual_test SOURCES dual_test.cc DEPS seanav::core Ceres::ceres)
seanav_add_test(core_tum_test SOURCES tum_test.cc DEPS seanav::core seanav_geographiclib)
# IMU fault detection on hand-made rows and on the simulator's injected faults.
seanav_add_test(core_imu_faults_test SOURCES imu_faults_test.cc DEPS seanav::core seanav::sim)
# The strict YAML reader of core/internal, on what its fuzz target found.
seanav_add_test(core_yaml_reader_test SOURCES yaml_reader_test.cc DEPS seanav::core seanav_yaml_reader)
seanav_add_test(core_body_point_test SOURCES body_point_test.cc DEPS seanav::core)
# The rest detector on rows made in the test (a parked, creeping and driving vehicle).
seanav_add_test(core_stationarity_test SOURCES stationarity_test.cc DEPS seanav::core)
seanav_add_test(core_state_layout_test SOURCES state_layout_test.cc DEPS seanav::core)
seanav_add_test(core_imu_calibration_test SOURCES imu_calibration_test.cc DEPS seanav::core)
seanav_add_test(core_calibration_csv_test SOURCES calibration_csv_test.cc DEPS seanav::core)
seanav_add_test(core_measurement_calibration_test SOURCES measurement_calibration_test.cc
  DEPS seanav::core)
