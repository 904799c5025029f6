#include "seanav/logs/rtklib_pos.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "text_fields.h"

namespace seanav::logs {

namespace {

constexpr std::int64_t kNsPerDay = 86400LL * kNsPerSecond;
// The times a solution may have: from the GPS epoch to the end of 2179, GPS week 10434, well
// inside the int64 ns of GpstNs (292 years), so no product of a date overflows.
constexpr int kFirstYear = 1980, kLastYear = 2179, kLastWeek = 10434;

// Days from 1970-01-01 to a proleptic Gregorian date: the era arithmetic of the civil
// calendar (400-year cycles of 146097 days; years counted from March so the leap day is last),
// as in H. Hinnant, "chrono-Compatible Low-Level Date Algorithms" (2013).
std::int64_t DaysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int yoe = static_cast<int>(y - era * 400);                 // [0, 399]
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;  // [0, 365]
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;           // [0, 146096]
  return era * 146097 + doe - 719468;
}

bool LeapYear(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// 1980-01-06 is day 3657 after 1970-01-01.
const std::int64_t kGpsEpochDays = DaysFromCivil(1980, 1, 6);

// The UTC dates (year, month; always the 1st) from which GPST - UTC grew by one second
// (IERS Bulletin C), after the GPS epoch.
constexpr int kLeapSecondDates[][2] = {{1981, 7}, {1982, 7}, {1983, 7}, {1985, 7}, {1988, 1},
                                       {1990, 1}, {1991, 1}, {1992, 7}, {1993, 7}, {1994, 7},
                                       {1996, 1}, {1997, 7}, {1999, 1}, {2006, 1}, {2009, 1},
                                       {2012, 7}, {2015, 7}, {2017, 1}};

using internal::Field;
using internal::LineReader;
using internal::Split;

// cov = sign(x) x^2: RTKLIB's signed square roots of the off-diagonal covariances.
double SignedSquare(double x) { return x < 0 ? -x * x : x * x; }

// Sigmas and correlations (NE, ED, DN) of a NED covariance from RTKLIB's ENU-signed fields
// sdn sde sdu sdne sdeu sdun; the sigmas are multiplied by `scale`, then the floor raises small
// ones, keeping the correlations. Returns true if a sigma had to be raised.
bool NedSigmas(const LineReader& r, const std::vector<Field>& f, std::size_t i0, double scale,
               double floor, const char* what, Eigen::Vector3d* sigma, Eigen::Vector3d* corr) {
  double s[3], c[3];
  for (int k = 0; k < 3; ++k) {
    s[k] = r.Number(f[i0 + k], what);
    if (s[k] < 0.0) r.Fail(f[i0 + k], std::string(what) + ": a sigma must be >= 0");
  }
  for (int k = 0; k < 3; ++k) c[k] = SignedSquare(r.Number(f[i0 + 3 + k], what));
  // cov(n, e) = c[0], cov(e, u) = c[1], cov(u, n) = c[2]; down = -up.
  const double cov_ne = c[0], cov_ed = -c[1], cov_dn = -c[2];
  auto rho = [&](double cov, double a, double b, const Field& at) {
    if (cov == 0.0) return 0.0;
    if (a <= 0.0 || b <= 0.0) r.Fail(at, std::string(what) + ": a covariance with a zero sigma");
    const double x = cov / (a * b);
    if (!(std::abs(x) < 1.0))
      r.Fail(at, std::string(what) + ": not a covariance (correlation " + std::to_string(x) +
                     ", beyond +-1)");
    return x;
  };
  *corr = Eigen::Vector3d(rho(cov_ne, s[0], s[1], f[i0 + 3]), rho(cov_ed, s[1], s[2], f[i0 + 4]),
                          rho(cov_dn, s[2], s[0], f[i0 + 5]));
  bool floored = false;
  for (int k = 0; k < 3; ++k) {
    s[k] *= scale;
    if (s[k] < floor) {
      s[k] = floor;
      floored = true;
    }
    if (!(s[k] > 0.0)) r.Fail(f[i0 + k], std::string(what) + ": a zero sigma (set a sigma floor)");
  }
  *sigma = Eigen::Vector3d(s[0], s[1], s[2]);
  Eigen::Matrix3d R;
  R << 1.0, (*corr)(0), (*corr)(2), (*corr)(0), 1.0, (*corr)(1), (*corr)(2), (*corr)(1), 1.0;
  if (R.llt().info() != Eigen::Success)
    r.Fail(f[i0 + 3], std::string(what) + ": the covariance is not positive definite");
  return floored;
}

}  // namespace

GpstNs GpstFromWeekSeconds(int week, double seconds_of_week) {
  return static_cast<GpstNs>(week) * 7 * kNsPerDay + SecondsToNs(seconds_of_week);
}

GpstNs GpstFromCalendar(int year, int month, int day, int hour, int minute, double second) {
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (year < kFirstYear || year > kLastYear)
    throw std::invalid_argument("the year " + std::to_string(year) + " is outside " +
                                std::to_string(kFirstYear) + " to " + std::to_string(kLastYear));
  if (month < 1 || month > 12 || day < 1 ||
      day > kDays[month - 1] + (month == 2 && LeapYear(year) ? 1 : 0))
    throw std::invalid_argument("not a date: " + std::to_string(year) + "/" +
                                std::to_string(month) + "/" + std::to_string(day));
  const double tod = hour * 3600.0 + minute * 60.0 + second;
  if (hour < 0 || hour > 23 || minute < 0 || minute > 59 || !(second >= 0.0) || !(second < 61.0) ||
      !(tod < 86400.0))
    throw std::invalid_argument("not a time of day");
  return (DaysFromCivil(year, month, day) - kGpsEpochDays) * kNsPerDay + SecondsToNs(tod);
}

int GpsUtcLeapSeconds(GpstNs utc) {
  int n = 0;
  for (const auto& d : kLeapSecondDates)
    if (utc >= (DaysFromCivil(d[0], d[1], 1) - kGpsEpochDays) * kNsPerDay) ++n;
  return n;
}

PosFile ReadRtklibPos(const std::string& path, const PosOptions& options) {
  std::ifstream in(path);
  if (!in) throw DataError(path + ": cannot open the RTKLIB solution file");
  PosFile out;
  std::string line;
  std::size_t n = 0;
  GpstNs last = 0;
  bool any = false;
  while (std::getline(in, line)) {
    ++n;
    const std::vector<Field> f = Split(line);
    if (f.empty()) continue;
    const LineReader r(path, n);
    if (f[0].text[0] == '%') {
      // The column line names the time system and the position format.
      if (line.find("latitude") != std::string::npos || line.find("x-ecef") != std::string::npos ||
          line.find("e-baseline") != std::string::npos) {
        if (line.find("x-ecef") != std::string::npos ||
            line.find("e-baseline") != std::string::npos)
          r.Fail("positions in ECEF or ENU: output lat/lon/height (RTKLIB: out-solformat=llh)");
        if (line.find("GPST") != std::string::npos)
          out.time_system = "GPST";
        else if (line.find("UTC") != std::string::npos)
          out.time_system = "UTC";
        else
          r.Fail("the time system is neither GPST nor UTC (RTKLIB: out-timesys=gpst or utc)");
      }
      continue;
    }
    if (out.time_system.empty())
      r.Fail("a solution before the header's column line (% ... latitude(deg) ...)");
    // The time: YYYY/MM/DD hh:mm:ss.sss, or week and seconds of week.
    if (f.size() < 2) r.Fail(f[0], "expected a time");
    GpstNs t = 0;
    if (f[0].text.find('/') != std::string::npos) {
      int y = 0, mo = 0, d = 0, h = 0, mi = 0;
      double s = 0.0;
      char rest = 0;
      if (std::sscanf(f[0].text.c_str(), "%d/%d/%d%c", &y, &mo, &d, &rest) != 3)
        r.Fail(f[0], "expected a date YYYY/MM/DD, got '" + f[0].text + "'");
      if (std::sscanf(f[1].text.c_str(), "%d:%d:%lf%c", &h, &mi, &s, &rest) != 3)
        r.Fail(f[1], "expected a time hh:mm:ss.sss, got '" + f[1].text + "'");
      try {
        t = GpstFromCalendar(y, mo, d, h, mi, s);
      } catch (const std::invalid_argument& e) {
        r.Fail(f[0], e.what());
      }
    } else {
      const int week = r.Integer(f[0], "GPS week");
      const double tow = r.Number(f[1], "seconds of week");
      if (week < 0 || week > kLastWeek || tow < 0.0 || tow >= 604800.0)
        r.Fail(f[0], "expected a GPS week in [0, " + std::to_string(kLastWeek) +
                         "] and seconds of week in [0, 604800)");
      t = GpstFromWeekSeconds(week, tow);
    }
    if (out.time_system == "UTC") t += GpsUtcLeapSeconds(t) * kNsPerSecond;
    const std::size_t nf = f.size() - 2;
    if (nf != 13 && nf != 22)
      r.Fail(f.back(),
             "expected 13 fields after the time (lat lon height Q ns sdn sde sdu sdne "
             "sdeu sdun age ratio) or 22 (with vn ve vu and their 6 sigmas), got " +
                 std::to_string(nf));
    if (any && (nf == 22) != out.has_velocity)
      r.Fail(f.back(), "the number of fields changed (with and without velocity)");
    out.has_velocity = nf == 22;
    PosEpoch e;
    e.line = n;
    e.gpst = t;
    const double lat = r.Number(f[2], "latitude"), lon = r.Number(f[3], "longitude");
    if (std::abs(lat) > 90.0) r.Fail(f[2], "latitude: expected degrees in [-90, 90]");
    if (std::abs(lon) > 180.0) r.Fail(f[3], "longitude: expected degrees in [-180, 180]");
    e.fix.pos = {lat * earth::kDegToRad, lon * earth::kDegToRad, r.Number(f[4], "height")};
    e.quality = r.Integer(f[5], "Q (quality flag)");
    e.satellites = r.Integer(f[6], "ns (satellites)");
    if (e.quality < 0 || e.satellites < 0) r.Fail(f[5], "Q and ns must be >= 0");
    PosOptions::QualitySigma qs;
    if (const auto it = options.sigma_by_quality.find(e.quality);
        it != options.sigma_by_quality.end())
      qs = it->second;
    const double floor_pos = qs.floor_pos_m > 0.0 ? qs.floor_pos_m : options.sigma_floor_pos_m;
    const double floor_vel =
        qs.floor_vel_m_s > 0.0 ? qs.floor_vel_m_s : options.sigma_floor_vel_m_s;
    if (NedSigmas(r, f, 7, qs.scale, floor_pos, "position sigma", &e.fix.sigma_pos,
                  &e.fix.corr_pos))
      ++out.floored_pos;
    e.age_s = r.Number(f[13], "age");
    e.ratio = r.Number(f[14], "ratio");
    if (out.has_velocity) {
      e.fix.has_velocity = true;
      const double vn = r.Number(f[15], "vn"), ve = r.Number(f[16], "ve"),
                   vu = r.Number(f[17], "vu");
      e.fix.v_n = Eigen::Vector3d(vn, ve, -vu);
      if (NedSigmas(r, f, 18, qs.scale, floor_vel, "velocity sigma", &e.fix.sigma_vel,
                    &e.fix.corr_vel))
        ++out.floored_vel;
    }
    if (any && t <= last)
      r.Fail(f[0], "the time does not increase (" + std::to_string(NsToSeconds(t - last)) +
                       " s after the previous epoch)");
    last = t;
    any = true;
    ++out.quality_counts[e.quality];
    if (!options.quality.empty() && !options.quality.count(e.quality)) {
      ++out.dropped_quality;
      continue;
    }
    out.epochs.push_back(e);
  }
  if (out.time_system.empty())
    throw DataError(path + ": no RTKLIB header line (% ... latitude(deg) ...): not a .pos file?");
  return out;
}

}  // namespace seanav::logs
