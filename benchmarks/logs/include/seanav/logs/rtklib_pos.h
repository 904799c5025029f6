// RTKLIB solution files (.pos): GNSS positions with their full covariance and, where present,
// velocities (docs/logs.md). RTKLIB (rtklib.com) is the most used open GNSS processing
// software; its solution format is documented in the RTKLIB manual, appendix B.
//
// Read: a header of lines starting with '%' (the column line says the time system: GPST, UTC;
// JST and ECEF/ENU/NMEA outputs are refused with the reason), then one epoch per line:
//   time (YYYY/MM/DD hh:mm:ss.sss, or GPS week and seconds of week), latitude, longitude (deg),
//   ellipsoidal height (m), Q (quality flag), ns (satellites; some writers print both as
//   floats), sdn sde sdu (m), sdne sdeu sdun (m, signed square roots of the covariances),
//   age (s), ratio, and optionally vn ve vu (m/s, vu up) with sdvn sdve sdvu sdvne sdveu sdvun.
// The covariances are rebuilt as cov(a, b) = sign(sdab) sdab^2, then turned to NED
// (cov(n, d) = -cov(n, u), cov(e, d) = -cov(e, u)). Every error names the file, the line and
// the column, and says what was expected (DataError, core/csv.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"

namespace seanav::logs {

/// ns since the GPS epoch, 1980-01-06 00:00:00 GPST (int64 spans 292 years).
using GpstNs = std::int64_t;

/// ns since the GPS epoch of a GPS week and seconds of week.
GpstNs GpstFromWeekSeconds(int week, double seconds_of_week);
/// ns since the GPS epoch of a calendar date and time of day in GPST. Throws
/// std::invalid_argument for an invalid date, a year outside 1980 to 2179, or a time outside
/// [0, 86400). The reader takes GPS weeks 0 to 10434 (the same span).
GpstNs GpstFromCalendar(int year, int month, int day, int hour, int minute, double second);
/// GPST - UTC (s) at a UTC instant given as ns since 1980-01-06 00:00:00 UTC: the leap seconds
/// inserted since 1980 (IERS Bulletin C; 18 s since 2017-01-01). Valid until the next leap
/// second is announced; none is as of 2026.
int GpsUtcLeapSeconds(GpstNs utc_since_gps_epoch);

struct PosOptions {
  /// Quality flags kept (RTKLIB: 1 fix, 2 float, 3 SBAS, 4 DGPS, 5 single, 6 PPP); epochs with
  /// another flag are dropped and counted. Empty = keep every flag.
  std::set<int> quality;
  /// Sigma floors (m, m/s): a smaller 1-sigma of a position or velocity axis is raised to the
  /// floor, its correlation coefficients kept. 0 = none. RTK "fixed" sigmas of a few mm
  /// understate real errors (multipath, antenna phase centre).
  double sigma_floor_pos_m = 0.0;
  double sigma_floor_vel_m_s = 0.0;
  /// Per quality flag (docs/logs.md, "Quality-aware sigmas"): the file's sigmas of an epoch with
  /// this flag are multiplied by `scale`, then raised to the floors (m, m/s; 0 takes the global
  /// floor above), the correlations kept. A flag without an entry: scale 1 and the global
  /// floors. RTKLIB's float and single solutions state sigmas that are too small for what they
  /// are (the drive log's author scales them by 2 and 5).
  struct QualitySigma {
    double scale = 1.0;
    double floor_pos_m = 0.0;
    double floor_vel_m_s = 0.0;
  };
  std::map<int, QualitySigma> sigma_by_quality;
};

struct PosEpoch {
  GpstNs gpst = 0;  ///< time of the solution, GPST
  GnssFix fix;      ///< fix.t is 0: the caller puts it on its data set's time base
  int quality = 0;  ///< Q
  int satellites = 0;
  double age_s = 0.0;
  double ratio = 0.0;
  std::size_t line = 0;  ///< line in the file
};

struct PosFile {
  std::string time_system;  ///< "GPST" or "UTC" (the file's; epochs are GPST either way)
  bool has_velocity = false;
  std::vector<PosEpoch> epochs;
  std::map<int, std::size_t> quality_counts;     ///< every epoch read, by quality flag
  std::size_t dropped_quality = 0;               ///< left out by options.quality
  std::size_t floored_pos = 0, floored_vel = 0;  ///< epochs whose sigmas were raised to a floor
};

/// Reads a .pos file. Epochs must strictly increase in time. Throws DataError.
PosFile ReadRtklibPos(const std::string& path, const PosOptions& options = {});

}  // namespace seanav::logs
