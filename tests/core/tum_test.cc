// TUM files (core/tum.h) against GeographicLib's local cartesian frame: the position of a
// point 30 km away and the orientation of a body there, in the frame at the origin; a file
// written and read back; bad lines refused with their line number.
#include "seanav/core/tum.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "seanav/core/csv.h"

namespace seanav {
namespace {

constexpr double kDeg = earth::kDegToRad;

// ENU <-> NED (its own inverse).
const Eigen::Matrix3d kEnuNed = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();

TEST(Tum, FrameIsGeographicLibsLocalCartesianAtTheOrigin) {
  const earth::Geodetic origin{59.5 * kDeg, 10.6 * kDeg, 12.0};
  const GeographicLib::LocalCartesian lc(59.5, 10.6, 12.0, GeographicLib::Geocentric::WGS84());
  const Eigen::Quaterniond q_nb(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()));
  for (const auto& [dlat, dlon, h] : std::vector<std::array<double, 3>>{
           {0.0, 0.0, 12.0}, {0.27, 0.0, 0.0}, {-0.1, 0.45, 40.0}, {0.2, -0.3, -5.0}}) {
    TumPose p;
    p.pos = earth::Geodetic{origin.lat + dlat * kDeg, origin.lon + dlon * kDeg, h};
    p.q_nb = q_nb;
    const TumRow r = ToTum(p, origin);
    double x, y, z;
    std::vector<double> M(9);
    lc.Forward(p.pos.lat / kDeg, p.pos.lon / kDeg, h, x, y, z, M);
    const Eigen::Vector3d ned(y, x, -z);
    EXPECT_LT((r.p - ned).norm(), 1e-6) << "dlat " << dlat << " dlon " << dlon;
    // v0 = M v1 with v1 in ENU at the point, v0 in ENU at the origin: C_lb = T M T C_nb.
    const Eigen::Matrix3d M_e =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(M.data());
    const Eigen::Matrix3d C_lb = kEnuNed * M_e * kEnuNed * q_nb.toRotationMatrix();
    EXPECT_LT((r.q.toRotationMatrix() - C_lb).norm(), 1e-12);
    EXPECT_GE(r.q.w(), 0.0);
  }
}

TEST(Tum, WrittenFileReadsBackWithItsHeader) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("seanav_tum_test_" + std::to_string(::getpid()) + ".tum"))
                               .string();
  const earth::Geodetic origin{59.5 * kDeg, 10.6 * kDeg, 0.0};
  std::vector<TruthRecord> truth(3);
  for (int k = 0; k < 3; ++k) {
    truth[static_cast<std::size_t>(k)].t = SecondsToNs(0.1 * k + 5.0);
    truth[static_cast<std::size_t>(k)].pos =
        earth::Geodetic{origin.lat + 1e-4 * k, origin.lon - 2e-4 * k, 1.5 * k};
    truth[static_cast<std::size_t>(k)].q_nb =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * k + 2.5, Eigen::Vector3d::UnitZ()));
  }
  const std::vector<TumPose> poses = TumPoses(truth);
  WriteTumFile(path, poses, origin, "IMU", "truth");
  const std::vector<TumRow> rows = ReadTumFile(path);
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const TumRow want = ToTum(poses[k], origin);
    EXPECT_EQ(rows[k].t, want.t);
    EXPECT_EQ(rows[k].p, want.p);  // shortest round-trip text: exact
    EXPECT_EQ(rows[k].q.coeffs(), want.q.coeffs());
  }
  std::ifstream in(path);
  std::string header((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(header.find("# frame: local level NED at the origin"), std::string::npos);
  EXPECT_NE(header.find("# point: IMU"), std::string::npos);
  EXPECT_NE(header.find("# origin: lat 59.500000000 deg, lon 10.600000000 deg, h 0.000 m"),
            std::string::npos);

  std::ofstream bad(path);
  bad << "# a comment\n1 2 3 4 0 0 0 1\n1 2 3 0 0 0 1\n";
  bad.close();
  try {
    ReadTumFile(path);
    ADD_FAILURE() << "a 7-number line was read";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3: expected 8 numbers"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace seanav
