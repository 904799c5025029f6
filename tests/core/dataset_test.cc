// Data set files: exact round trip, and every reader error path with a small malformed file
// (the message must name the file, the line and the column).
#include "seanav/core/dataset.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "seanav/sim/provenance.h"
#include "seanav/sim/sensors.h"
#include "seanav/sim/simulate.h"

namespace seanav {
namespace {

using namespace seanav::sim;

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ScenarioPath(const std::string& name) {
  return std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml";
}

class DatasetFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("seanav_dataset_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    Scenario sc = LoadScenario(ScenarioPath("harbour"));
    sc.segments.resize(3);  // ~1 min keeps the files small
    SimulationOptions so;
    so.seed = 11;
    data_ = Simulate(sc, so);
    WriteDataset(data_, dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Replaces line `line` (1-based) of a file by `text` (or deletes it if text is "<delete>").
  void EditLine(const std::string& file, int line, const std::string& text) {
    const std::string p = dir_ + "/" + file;
    std::ifstream in(p);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    in.close();
    if (text == "<delete>") {
      lines.erase(lines.begin() + (line - 1));
    } else {
      lines[static_cast<std::size_t>(line - 1)] = text;
    }
    std::ofstream out(p, std::ios::trunc);
    for (const auto& l : lines) out << l << '\n';
  }
  std::string Line(const std::string& file, int line) {
    std::ifstream in(dir_ + "/" + file);
    std::string l;
    for (int i = 0; i < line; ++i) std::getline(in, l);
    return l;
  }
  std::string ReadError() {
    try {
      ReadDataset(dir_);
    } catch (const DataError& e) {
      return e.what();
    }
    return "no error";
  }

  // Replaces the text from `from` to the end of its line in dataset.yaml by `to`.
  void EditYaml(const std::string& from, const std::string& to) {
    std::ifstream in(dir_ + "/dataset.yaml");
    std::stringstream all;
    all << in.rdbuf();
    std::string y = all.str();
    const std::size_t at = y.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    y.replace(at, y.find('\n', at) - at, to);
    std::ofstream(dir_ + "/dataset.yaml", std::ios::trunc) << y;
  }

  std::string dir_;
  Dataset data_;
};

TEST_F(DatasetFiles, RoundTripIsExact) {
  const Dataset r = ReadDataset(dir_);
  ASSERT_EQ(r.imu.size(), data_.imu.size());
  ASSERT_EQ(r.gnss.size(), data_.gnss.size());
  ASSERT_EQ(r.truth.size(), data_.truth.size());
  for (std::size_t i = 0; i < r.imu.size(); ++i) {
    ASSERT_EQ(r.imu[i].t, data_.imu[i].t);
    ASSERT_EQ(r.imu[i].w_b, data_.imu[i].w_b);
    ASSERT_EQ(r.imu[i].f_b, data_.imu[i].f_b);
  }
  // Positions: degrees <-> radians costs at most an ulp or two: far under the 1e-6 m asked for.
  double worst = 0.0;
  for (std::size_t i = 0; i < r.truth.size(); ++i) {
    worst = std::max(worst, earth::NedDifference(r.truth[i].pos, data_.truth[i].pos).norm());
    worst =
        std::max(worst, earth::NedDifference(r.truth[i].antenna, data_.truth[i].antenna).norm());
    ASSERT_EQ(r.truth[i].v_n, data_.truth[i].v_n);
    ASSERT_EQ(r.truth[i].b_a, data_.truth[i].b_a);
  }
  for (std::size_t i = 0; i < r.gnss.size(); ++i) {
    worst = std::max(worst, earth::NedDifference(r.gnss[i].pos, data_.gnss[i].pos).norm());
    ASSERT_EQ(r.gnss[i].v_n, data_.gnss[i].v_n);
    ASSERT_TRUE(r.gnss[i].has_velocity);
  }
  std::printf("[figure] data set round trip: worst position change %.2e m\n", worst);
  EXPECT_LT(worst, 1e-8);
  EXPECT_EQ(r.info.initial.t, data_.info.initial.t);
  EXPECT_EQ(r.info.initial.v_n, data_.info.initial.v_n);
  EXPECT_EQ(r.info.imu_noise.gyro_noise, data_.info.imu_noise.gyro_noise);
  EXPECT_EQ(r.info.gnss.lever_arm_b, data_.info.gnss.lever_arm_b);
  EXPECT_EQ(r.info.seed, 11u);
  EXPECT_FALSE(r.info.earth.flat_earth);
}

// A series of `kind` with `n` rows from t = 1 s, every z component `value`, sigma 0.02.
MeasurementSeries Series(const std::string& kind, double value, int n = 3,
                         const std::string& file = "") {
  MeasurementSeries ms;
  ms.kind = kind;
  ms.file = file;
  for (int k = 0; k < n; ++k) {
    Measurement m;
    m.t = (k + 1) * kNsPerSecond;
    m.z = Eigen::Vector3d::Constant(value);
    m.R = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
    ms.rows.push_back(m);
  }
  return ms;
}

// Two series of one kind used to both write <kind>.csv (the second over the first, each
// dataset.yaml entry then reading the same rows). Each gets a file of its own now; a name asked
// for is kept and the automatic ones go around it; a clash of names asked for is an error, on
// writing and on reading.
TEST_F(DatasetFiles, SeriesOfOneKindGetAFileEach) {
  Dataset d = data_;
  d.series = {Series("zero_velocity", 0.1), Series("zero_velocity", 0.2),
              Series("zero_velocity", 0.3, 3, "zero_velocity_2.csv")};
  WriteDataset(d, dir_);
  EXPECT_TRUE(fs::exists(dir_ + "/zero_velocity.csv"));
  EXPECT_TRUE(fs::exists(dir_ + "/zero_velocity_2.csv"));
  EXPECT_TRUE(fs::exists(dir_ + "/zero_velocity_3.csv"));
  const Dataset r = ReadDataset(dir_);
  ASSERT_EQ(r.series.size(), 3u);
  EXPECT_EQ(r.series[0].file, "zero_velocity.csv");
  EXPECT_EQ(r.series[1].file, "zero_velocity_3.csv");
  EXPECT_EQ(r.series[2].file, "zero_velocity_2.csv");
  const double values[3] = {0.1, 0.2, 0.3};
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(r.series[k].rows.size(), 3u);
    EXPECT_EQ(r.series[k].rows[1].z(0), values[k]) << "series " << k + 1;
  }

  Dataset clash = data_;
  clash.series = {Series("zero_velocity", 0.1, 3, "zupt.csv"),
                  Series("zero_angular_rate", 0.0, 3, "zupt.csv")};
  try {
    WriteDataset(clash, dir_ + "_clash");
    ADD_FAILURE() << "two series named one file";
  } catch (const DataError& e) {
    EXPECT_THAT(e.what(), HasSubstr("series 2 (zero_angular_rate) names the file 'zupt.csv'"));
  }
  EXPECT_FALSE(fs::exists(dir_ + "_clash/dataset.yaml"));  // refused before anything is written
  fs::remove_all(dir_ + "_clash");
  clash.series = {Series("zero_velocity", 0.1, 3, "gnss.csv")};
  EXPECT_THROW(WriteDataset(clash, dir_ + "_clash"), DataError);
  fs::remove_all(dir_ + "_clash");

  EditYaml("file: zero_velocity_3.csv", "file: zero_velocity.csv");
  EXPECT_THAT(ReadError(), HasSubstr("measurements[2].file: 'zero_velocity.csv' is already read"));
}

TEST(DatasetRealistic, ErrorModelAndDrawnErrorsRoundTrip) {
  Scenario sc = LoadScenario(ScenarioPath("harbour"));
  sc.segments.resize(2);
  sc.gnss_errors.gm_sigma_pos = Eigen::Vector3d(0.5, 0.6, 1.0);
  sc.gnss_errors.outages = {{10.0, 20.0}};
  sc.gnss_errors.latency = 0.05;
  SimulationOptions so;
  so.model = "realistic";
  so.imu_grade = "consumer";
  const Dataset d = Simulate(sc, so);
  const std::string dir =
      (fs::temp_directory_path() / ("seanav_dataset_realistic_" + std::to_string(::getpid())))
          .string();
  WriteDataset(d, dir);
  const Dataset r = ReadDataset(dir);
  fs::remove_all(dir);
  // Core keeps the simulator's record verbatim; the simulator reads it back.
  ASSERT_EQ(r.info.records.size(), d.info.records.size());
  for (std::size_t k = 0; k < r.info.records.size(); ++k) {
    EXPECT_EQ(r.info.records[k].path, d.info.records[k].path);
    EXPECT_GT(r.info.records[k].line, 0);
  }
  const Provenance pr = ReadProvenance(r.info), pd = ReadProvenance(d.info);
  ASSERT_TRUE(pr.has_realistic_imu);
  EXPECT_EQ(pr.imu.gyro_scale_sigma, pd.imu.gyro_scale_sigma);
  EXPECT_EQ(pr.imu.gyro_bias_instability, pd.imu.gyro_bias_instability);
  EXPECT_EQ(pr.drawn.accel_misalignment, pd.drawn.accel_misalignment);
  EXPECT_EQ(pr.drawn.gyro_g_sensitivity, pd.drawn.gyro_g_sensitivity);
  EXPECT_GT(pr.drawn.gyro_scale.norm(), 0.0);  // consumer: 3000 ppm sigma
  ASSERT_TRUE(pr.has_gnss_errors);
  EXPECT_EQ(pr.gnss.gm_sigma_pos, sc.gnss_errors.gm_sigma_pos);
  ASSERT_EQ(pr.gnss.outages.size(), 1u);
  EXPECT_EQ(pr.gnss.outages[0].second, 20.0);
  EXPECT_EQ(pr.gnss.latency, 0.05);
  // Written again, the records are the same bytes.
  const std::string dir2 = dir + "_again";
  WriteDataset(r, dir2);
  const Dataset r2 = ReadDataset(dir2);
  fs::remove_all(dir2);
  for (std::size_t k = 0; k < r.info.records.size(); ++k)
    EXPECT_EQ(r2.info.records[k].yaml, r.info.records[k].yaml);
  // The matched data set has no realistic section.
  so.model = "matched";
  EXPECT_FALSE(ReadProvenance(Simulate(sc, so).info).has_realistic_imu);
}

TEST_F(DatasetFiles, GnssCorrelationsRoundTripAndAreChecked) {
  // Full covariances, as RTKLIB gives them: correlation columns when gnss.correlations is set.
  Dataset d = data_;
  d.info.gnss.correlations = true;
  for (std::size_t k = 0; k < d.gnss.size(); ++k) {
    d.gnss[k].corr_pos = Eigen::Vector3d(0.3, -0.2, 0.1 * (k % 3));
    d.gnss[k].corr_vel = Eigen::Vector3d(-0.1, 0.05, 0.2);
  }
  WriteDataset(d, dir_);
  EXPECT_EQ(Line("gnss.csv", 1),
            "t_s,lat_deg,lon_deg,h_m,sigma_n_m,sigma_e_m,sigma_d_m,corr_ne,corr_ed,corr_dn,vn_m_s,"
            "ve_m_s,vd_m_s,sigma_vn_m_s,sigma_ve_m_s,sigma_vd_m_s,corr_vne,corr_ved,corr_vdn");
  const Dataset r = ReadDataset(dir_);
  ASSERT_TRUE(r.info.gnss.correlations);
  ASSERT_EQ(r.gnss.size(), d.gnss.size());
  for (std::size_t k = 0; k < r.gnss.size(); ++k) {
    EXPECT_EQ(r.gnss[k].corr_pos, d.gnss[k].corr_pos);
    EXPECT_EQ(r.gnss[k].corr_vel, d.gnss[k].corr_vel);
  }
  const Eigen::Matrix3d P = r.gnss[5].PositionCovariance();
  const Eigen::Vector3d s = r.gnss[5].sigma_pos;
  EXPECT_DOUBLE_EQ(P(0, 1), 0.3 * s(0) * s(1));
  EXPECT_DOUBLE_EQ(P(2, 1), -0.2 * s(1) * s(2));
  EXPECT_EQ(P, P.transpose());
  // A correlation outside (-1, 1) is refused with file, line and column.
  std::string row = Line("gnss.csv", 3);
  const std::size_t c = row.find(",0.3,");
  ASSERT_NE(c, std::string::npos);
  row.replace(c, 5, ",1.5,");
  EditLine("gnss.csv", 3, row);
  EXPECT_THAT(ReadError(), HasSubstr("gnss.csv:3:8 (corr_ne): a correlation must be in (-1, 1)"));
  // Correlations without the flag would be lost: writing refuses them.
  d.info.gnss.correlations = false;
  EXPECT_THROW(WriteDataset(d, dir_), DataError);
}

TEST_F(DatasetFiles, MissingFiles) {
  fs::remove(dir_ + "/gnss.csv");
  EXPECT_THAT(ReadError(), HasSubstr("gnss.csv: cannot open"));
  fs::remove(dir_ + "/dataset.yaml");
  EXPECT_THAT(ReadError(), HasSubstr("dataset.yaml: missing"));
  fs::remove_all(dir_);
  EXPECT_THAT(ReadError(), HasSubstr("not a directory"));
}

TEST_F(DatasetFiles, WrongHeader) {
  EditLine("imu.csv", 1,
           "t_s,gyro_x_rad_s,gyro_y_deg_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2");
  EXPECT_THAT(ReadError(),
              HasSubstr("imu.csv:1:3: header: expected 'gyro_y_rad_s', got 'gyro_y_deg_s'"));
}

TEST_F(DatasetFiles, WrongColumnCount) {
  EditLine("imu.csv", 5, Line("imu.csv", 5) + ",1.0");
  EXPECT_THAT(ReadError(), HasSubstr("imu.csv:5: expected 7 fields"));
}

TEST_F(DatasetFiles, NotANumber) {
  std::string l = Line("gnss.csv", 4);
  l.replace(l.find(',') + 1, 3, "x.5");  // corrupt the latitude
  EditLine("gnss.csv", 4, l);
  EXPECT_THAT(ReadError(), HasSubstr("gnss.csv:4:2 (lat_deg): expected a number, got"));
}

TEST_F(DatasetFiles, NaNIsRefused) {
  EditLine("imu.csv", 9, "0.080000000,nan,0,0,0,0,-9.8");
  EXPECT_THAT(ReadError(),
              HasSubstr("imu.csv:9:2 (gyro_x_rad_s): expected a finite number, got 'nan'"));
}

TEST_F(DatasetFiles, TimeGoingBackwardsOrRepeating) {
  std::string l = Line("imu.csv", 10);
  EditLine("imu.csv", 10, "0.080000000" + l.substr(l.find(',')));  // row 9 ends at 0.09 s
  EXPECT_THAT(ReadError(), HasSubstr("imu.csv:10:1 (t_s): time 0.080000000 s does not increase"));
  SetUp();
  l = Line("truth.csv", 3);
  EditLine("truth.csv", 3, Line("truth.csv", 2));  // a repeated row
  EXPECT_THAT(ReadError(), HasSubstr("truth.csv:3:1 (t_s): time 0.000000000 s does not increase"));
}

TEST_F(DatasetFiles, MalformedTime) {
  std::string l = Line("imu.csv", 2);
  EditLine("imu.csv", 2, "0.0100000001" + l.substr(l.find(',')));
  EXPECT_THAT(ReadError(),
              HasSubstr("imu.csv:2:1 (t_s): expected a time in seconds with at most 9 decimals"));
}

TEST_F(DatasetFiles, TruncatedFileIsNoticed) {
  const int n = static_cast<int>(data_.gnss.size()) + 1;
  EditLine("gnss.csv", n, "<delete>");
  EXPECT_THAT(ReadError(), HasSubstr("gnss.csv: " + std::to_string(n - 2) +
                                     " data rows, but dataset.yaml says"));
}

TEST_F(DatasetFiles, BlankLineInside) {
  EditLine("imu.csv", 6, "");
  EXPECT_THAT(ReadError(), HasSubstr("imu.csv:7: blank line inside the data"));
}

TEST_F(DatasetFiles, BadSigmaAndBadYaml) {
  std::string l = Line("gnss.csv", 3);
  // sigma_n is the 5th field: set it to 0.
  std::vector<std::string> f;
  std::stringstream ss(l);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  f[4] = "0";
  std::string joined;
  for (std::size_t i = 0; i < f.size(); ++i) joined += (i ? "," : "") + f[i];
  EditLine("gnss.csv", 3, joined);
  EXPECT_THAT(ReadError(), HasSubstr("gnss.csv:3:5 (sigma_n_m): a sigma must be > 0"));
  SetUp();
  std::ifstream in(dir_ + "/dataset.yaml");
  std::stringstream all;
  all << in.rdbuf();
  std::string y = all.str();
  y.replace(y.find("rate_hz: 100"), 12, "rate_hz: fast");
  std::ofstream(dir_ + "/dataset.yaml", std::ios::trunc) << y;
  EXPECT_THAT(ReadError(), HasSubstr("imu.rate_hz: expected a number"));
}

// Inputs dataset_fuzz found escaping the reader: each must be a DataError naming the line.
TEST_F(DatasetFiles, FuzzFindingsAreRefusedWithTheLine) {
  // The initial quaternion's numbers went to yaml-cpp unchecked (YAML::BadConversion).
  EditYaml("q_nb_wxyz:", "q_nb_wxyz: [1, 0, 0, x]");
  EXPECT_THAT(ReadError(),
              ::testing::MatchesRegex(
                  ".*dataset.yaml:[0-9]+: initial.q_nb_wxyz: expected a number, got 'x'"));
  // A time of 10 digits of seconds beyond int64 ns overflowed (undefined behaviour) in ParseTime.
  SetUp();
  EditLine("imu.csv", 2, "9999999999.1" + Line("imu.csv", 2).substr(Line("imu.csv", 2).find(',')));
  EXPECT_THAT(ReadError(), HasSubstr("imu.csv:2:1 (t_s): expected a time in seconds"));
  TimeNs t = 0;
  EXPECT_TRUE(ParseTime("9223372035.999999999", &t));
  EXPECT_EQ(t, 9223372035999999999);
  EXPECT_TRUE(ParseTime("-9223372035.999999999", &t));
  EXPECT_EQ(t, -9223372035999999999);
  EXPECT_FALSE(ParseTime("9223372036", &t));
}

TEST_F(DatasetFiles, UnmodelledErrorsAndCorrelatedGnssRoundTripAndAreChecked) {
  // A realistic data set states them (the sigmas, for the estimators); a matched one does not.
  EXPECT_TRUE(data_.info.imu_unmodelled.IsZero());
  Scenario sc = LoadScenario(ScenarioPath("trawler"));
  sc.segments.resize(1);
  sc.segments[0].duration = 20.0;
  SimulationOptions so;
  so.model = "realistic";
  const Dataset d = Simulate(sc, so);
  EXPECT_EQ(d.info.imu_unmodelled.gyro_scale,
            ImuGradePreset("industrial").realistic.gyro_scale_sigma);
  EXPECT_EQ(d.info.gnss.correlated_tau_pos, 60.0);
  WriteDataset(d, dir_);
  const Dataset r = ReadDataset(dir_);
  const ImuUnmodelledErrors &a = d.info.imu_unmodelled, &b = r.info.imu_unmodelled;
  EXPECT_EQ(a.gyro_scale, b.gyro_scale);
  EXPECT_EQ(a.accel_misalignment, b.accel_misalignment);
  EXPECT_EQ(a.gyro_g_sensitivity, b.gyro_g_sensitivity);
  EXPECT_EQ(a.accel_vertical_coupling, b.accel_vertical_coupling);
  EXPECT_EQ(a.gyro_bias_instability, b.gyro_bias_instability);
  EXPECT_EQ(a.accel_bias_instability, b.accel_bias_instability);
  EXPECT_EQ(r.info.gnss.correlated_sigma_pos, d.info.gnss.correlated_sigma_pos);
  EXPECT_EQ(r.info.gnss.correlated_sigma_vel, d.info.gnss.correlated_sigma_vel);
  EXPECT_EQ(r.info.gnss.correlated_tau_vel, d.info.gnss.correlated_tau_vel);
  // Refused: a negative sigma, a misspelt key, a correlated error without its time.
  std::ifstream in(dir_ + "/dataset.yaml");
  std::stringstream all;
  all << in.rdbuf();
  const std::string y = all.str();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = y;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    std::ofstream(dir_ + "/dataset.yaml", std::ios::trunc) << t;
    return ReadError();
  };
  EXPECT_THAT(with("gyro_scale: ", "gyro_scale: -"),
              HasSubstr("gyro_scale must be finite and >= 0"));
  EXPECT_THAT(with("gyro_scale: ", "gyro_scal: "),
              HasSubstr("imu.unmodelled: unknown key 'gyro_scal'"));
  EXPECT_THAT(with("tau_pos_s: 60", "tau_pos_s: 0"), HasSubstr("need a correlation time > 0"));
}

TEST_F(DatasetFiles, OptionalKeysMayBeLeftOutAndUnknownKeysAreRefused) {
  auto yaml = [&] {
    std::ifstream in(dir_ + "/dataset.yaml");
    std::stringstream all;
    all << in.rdbuf();
    return all.str();
  };
  auto put = [&](const std::string& y) {
    std::ofstream(dir_ + "/dataset.yaml", std::ios::trunc) << y;
  };
  auto drop_line = [](std::string y, const std::string& key) {
    const std::size_t a = y.find(key);
    EXPECT_NE(a, std::string::npos) << key;
    const std::size_t b = y.rfind('\n', a);
    y.erase(b, y.find('\n', a) - b);
    return y;
  };
  // Without velocity fixes there is no velocity sigma to state: not written, not required.
  Dataset d = data_;
  d.info.gnss.velocity = false;
  for (GnssFix& f : d.gnss) f.has_velocity = false;
  WriteDataset(d, dir_);
  EXPECT_EQ(yaml().find("sigma_vel_m_s: ["), yaml().rfind("sigma_vel_m_s: ["));  // initial's only
  const Dataset r = ReadDataset(dir_);
  EXPECT_FALSE(r.info.gnss.velocity);
  // time_offset_s defaults to 0, latency_s to 0, correlations to false.
  put(drop_line(yaml(), "time_offset_s:"));
  EXPECT_EQ(ReadDataset(dir_).info.gnss.time_offset, 0.0);
  // With velocity fixes the sigma is required.
  SetUp();
  const std::string full = yaml();
  const std::size_t g = full.find("\ngnss:");
  ASSERT_NE(g, std::string::npos);
  std::string y = full;
  const std::size_t v = y.find("sigma_vel_m_s", g);
  y.replace(v, 13, "sigma_xel_m_s");
  put(y);
  EXPECT_THAT(ReadError(), HasSubstr("gnss: unknown key 'sigma_xel_m_s'"));
  // A misspelt key anywhere is refused with its line, not ignored.
  put(full + "trth: {file: truth.csv}\n");
  EXPECT_THAT(ReadError(), HasSubstr("dataset: unknown key 'trth'"));
  y = full;
  y.replace(y.find("rate_hz: 100"), 12, "rate_hz: 100\n  gyro_noise: 1");
  put(y);
  EXPECT_THAT(ReadError(), HasSubstr("imu: unknown key 'gyro_noise'"));
}

// Scenario files: unknown keys, unknown segment types, missing fields, with file:line.
class ScenarioFiles : public ::testing::Test {
 protected:
  std::string Error(const std::string& text) {
    const std::string p = (fs::temp_directory_path() /
                           ("seanav_scenario_test_" + std::to_string(::getpid()) + ".yaml"))
                              .string();
    std::ofstream(p, std::ios::trunc) << text;
    try {
      LoadScenario(p);
    } catch (const ScenarioError& e) {
      fs::remove(p);
      return std::string(e.what()).substr(p.size());
    }
    fs::remove(p);
    return "no error";
  }
  const std::string head_ = "name: t\nearth: flat\norigin: {lat_deg: 60, lon_deg: 5}\n";
};

TEST_F(ScenarioFiles, ErrorsNameTheLine) {
  EXPECT_EQ(Error(head_ + "segments:\n  - {type: cruise, duration_s: 10}\n"), "no error");
  EXPECT_THAT(Error(head_ + "segmnts:\n  - {type: cruise, duration_s: 10}\n"),
              HasSubstr(":4: scenario: unknown key 'segmnts'"));
  EXPECT_THAT(
      Error(head_ +
            "segments:\n  - {type: cruise, duration_s: 10}\n  - {type: spin, duration_s: 1}\n"),
      HasSubstr(":6: segments[2]: unknown type 'spin'"));
  EXPECT_THAT(Error(head_ + "segments:\n  - {type: turn, angle_deg: 90}\n"),
              HasSubstr(":5: segments[1]: a turn needs rate_deg_s or radius_m"));
  EXPECT_THAT(Error(head_ + "segments:\n  - {type: speed, to_m_s: 3, duration_s: ten}\n"),
              HasSubstr(":5: segments[1].duration_s: expected a number, got 'ten'"));
  EXPECT_THAT(Error(head_ + "segments:\n  - {type: turn, angle_deg: 90, radius_m: 10}\n"),
              HasSubstr("needs a speed > 0"));
  EXPECT_THAT(Error("name: t\nearth: round\norigin: {lat_deg: 60, lon_deg: 5}\nsegments: []\n"),
              HasSubstr(":2: earth: expected 'flat' or 'wgs84'"));
  EXPECT_THAT(Error(head_ + "segments: [\n"), HasSubstr("YAML syntax"));
}

// Sea-state integers cast from doubles out of int's or uint64's range (undefined behaviour,
// UBSan through scenario_fuzz on hand-made inputs): now refused with the line.
TEST_F(ScenarioFiles, SeaStateWholeNumbersAreCheckedBeforeTheirCast) {
  const std::string tail = "segments:\n  - {type: cruise, duration_s: 10}\n";
  EXPECT_THAT(Error(head_ + "sea_state: {number: 1e30}\n" + tail),
              HasSubstr(":4: sea_state.number: expected a whole number in [0, 1000000]"));
  EXPECT_THAT(Error(head_ + "sea_state: {number: 4, components: 1e30}\n" + tail),
              HasSubstr(":4: sea_state.components: expected a whole number in [0, 1000000]"));
  EXPECT_THAT(Error(head_ + "sea_state: {number: 4, seed: -5}\n" + tail),
              HasSubstr(":4: sea_state.seed: expected a whole number in [0, 9007199254740992]"));
  EXPECT_THAT(Error(head_ + "sea_state: {number: 4.5}\n" + tail),
              HasSubstr(":4: sea_state.number: expected a whole number"));
  EXPECT_EQ(Error(head_ + "sea_state: {number: 4, seed: 7}\n" + tail), "no error");
}

TEST(Scenarios, AllShippedScenariosLoad) {
  for (const char* name : {"paper_straight", "paper_turn", "harbour", "coastal"}) {
    const Scenario s = LoadScenario(ScenarioPath(name));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.excites.empty()) << name;
    const double T = s.MakeVoyage().duration();
    if (std::string(name).rfind("paper", 0) == 0) {
      EXPECT_NEAR(T, 180.0, 1e-9) << name;  // the paper's manoeuvres last 180 s
      EXPECT_TRUE(s.earth.flat_earth);
      EXPECT_EQ(s.gnss.lever_arm_b, Eigen::Vector3d::Zero());
    }
  }
  EXPECT_NEAR(LoadScenario(ScenarioPath("coastal")).MakeVoyage().duration(), 1800.0, 1.0);
  EXPECT_NEAR(LoadScenario(ScenarioPath("harbour")).MakeVoyage().duration(), 900.0, 60.0);
}

}  // namespace
}  // namespace seanav
