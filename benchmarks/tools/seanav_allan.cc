// seanav-allan: the overlapping Allan deviation of each IMU axis of an imu.csv, the noise
// parameters read off it, and the dataset.yaml / estimator values they give (docs/allan.md).
#include <algorithm>
#include <array>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "app_common.h"
#include "seanav/core/csv.h"
#include "seanav/core/dataset.h"
#include "seanav/eval/allan.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace seanav;
using namespace seanav::eval;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kMg = 9.80665e-3;  // m/s^2

const std::array<const char*, 6> kAxes = {"gyro_x",  "gyro_y",  "gyro_z",
                                          "accel_x", "accel_y", "accel_z"};

struct ImuSeries {
  std::vector<TimeNs> t;
  std::array<std::vector<double>, 6> y;  // gyro x, y, z (rad/s), accel x, y, z (m/s^2)
};

ImuSeries ReadImu(const std::string& path, bool quiet) {
  CsvReader r(path, ImuColumns());
  ImuSeries s;
  while (r.Next()) {
    s.t.push_back(r.Time(0));
    for (int a = 0; a < 6; ++a) s.y[static_cast<std::size_t>(a)].push_back(r.Number(a + 1));
    if (!quiet && s.t.size() % 1'000'000 == 0)
      std::fprintf(stderr, "\rreading %s: %zu rows", path.c_str(), s.t.size());
  }
  if (!quiet && s.t.size() >= 1'000'000)
    std::fprintf(stderr, "\rreading %s: %zu rows, done\n", path.c_str(), s.t.size());
  return s;
}

// The sample interval: the median of the row intervals; every interval must be within `tol`
// (relative) of it, else a DataError at the first row that is not, with the count of others.
double SampleInterval(const ImuSeries& s, const std::string& path, double tol) {
  if (s.t.size() < 2)
    throw DataError(path + ": " + std::to_string(s.t.size()) +
                    " rows; the Allan deviation needs a long static log");
  std::vector<TimeNs> d(s.t.size() - 1);
  for (std::size_t i = 1; i < s.t.size(); ++i) {
    d[i - 1] = s.t[i] - s.t[i - 1];
    if (d[i - 1] <= 0)  // row i is on line i + 2 (the header is line 1; blank lines are refused)
      throw DataError(path + ":" + std::to_string(i + 2) + ":1 (t_s): time " + FormatTime(s.t[i]) +
                      " does not increase (previous row " + FormatTime(s.t[i - 1]) + ")");
  }
  std::vector<TimeNs> sorted = d;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const double med = NsToSeconds(sorted[sorted.size() / 2]);
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (std::abs(NsToSeconds(d[i]) - med) > tol * med && bad++ == 0) first = i + 1;
  if (bad > 0) {
    char buf[400];
    std::snprintf(
        buf, sizeof buf,
        ":%zu:1 (t_s): interval %.9f s after the previous row differs from the median "
        "interval %.9f s by more than %g%% (%zu such intervals in the file): the Allan deviation "
        "needs uniform sampling (a gap, or use --dt-tolerance for jitter)",
        first + 2, NsToSeconds(d[first - 1]), med, 100 * tol, bad);
    throw DataError(path + buf);
  }
  return med;
}

// "value" or "< value" (an upper bound) in a printf format.
std::string Num(double v, bool ok, const char* fmt) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return (ok ? "" : "< ") + std::string(buf);
}

// "SI (conventional)", "< " in front of an upper bound.
std::string Cell(double si, double conv, bool ok, const char* unit) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s%.3e (%.3g %s)", ok ? "  " : "< ", si, conv, unit);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::string imu, out;
  double tol = 0.01;
  po::options_description opts(
      "seanav-allan: overlapping Allan deviation of each gyro and accelerometer axis of a static\n"
      "IMU log, the white noise (N), bias instability (B) and rate random walk (K) read off it,\n"
      "and the imu section of dataset.yaml they give (docs/allan.md)\n\n"
      "Usage: seanav-allan IMU.csv [--out DIR] [--no-plot] [--dt-tolerance F] "
      "[--quiet]\n\nOptions");
  opts.add_options()("help,h", "print this help")("version", "print the version")(
      "imu", po::value(&imu), "imu.csv (docs/dataset_format.md), a static log of an hour or more")(
      "out,o", po::value(&out)->default_value("allan"),
      "output folder: allan.csv, allan_params.csv, allan.png")("no-plot", "do not draw allan.png")(
      "dt-tolerance", po::value(&tol)->default_value(0.01),
      "largest relative departure of a row interval from the median interval")(
      "quiet,q", "no progress on stderr");
  po::positional_options_description pos;
  pos.add("imu", 1);
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-allan", argc, argv, opts, &vm, &pos); rc >= 0)
    return rc;
  if (imu.empty() || !(tol > 0.0 && tol < 0.5)) {
    std::cerr << "seanav-allan: "
              << (imu.empty() ? "the IMU.csv argument is required"
                              : "--dt-tolerance must be in (0, 0.5)")
              << "\n(see seanav-allan --help)\n";
    return 2;
  }
  const bool quiet = vm.count("quiet") > 0;
  int status = 0;
  try {
    const ImuSeries s = ReadImu(imu, quiet);
    const double dt = SampleInterval(s, imu, tol);
    std::vector<AllanCurve> curves;
    std::vector<AllanParameters> params;
    for (std::size_t a = 0; a < 6; ++a) {
      if (!quiet) std::fprintf(stderr, "\rAllan deviation: %-7s (%zu/6)", kAxes[a], a + 1);
      curves.push_back(OverlappingAllanDeviation(s.y[a], dt));
      params.push_back(ReadAllanParameters(curves.back()));
    }
    if (!quiet) std::fprintf(stderr, "\rAllan deviation: done          \n");

    fs::create_directories(out);
    const AllanCurve& c0 = curves[0];
    std::vector<std::string> cols{"tau_s", "clusters"};
    for (std::size_t a = 0; a < 6; ++a)
      cols.push_back(std::string("adev_") + kAxes[a] + (a < 3 ? "_rad_s" : "_m_s2"));
    CsvWriter w(out + "/allan.csv", cols);
    for (std::size_t i = 0; i < c0.tau.size(); ++i) {
      w.Number(c0.tau[i]).Number(c0.clusters[i]);
      for (const AllanCurve& c : curves) w.Number(c.adev[i]);
      w.EndRow();
    }
    w.Close();
    {
      // One row per axis: the read-off values in SI (N rate/sqrt(Hz), K rate/sqrt(s), B rate) and
      // the tau ranges of the fits; *_identified 0 marks an upper bound.
      AtomicFile file(out + "/allan_params.csv");
      std::ofstream& f = file.stream();
      f << "axis,N,N_identified,N_tau_min_s,N_tau_max_s,K,K_identified,K_tau_min_s,K_tau_max_s,B,B_"
           "identified,"
           "adev_min,tau_min_s\n";
      for (std::size_t a = 0; a < 6; ++a) {
        const AllanParameters& p = params[a];
        f << kAxes[a] << ',' << FormatDouble(p.white) << ',' << p.white_identified << ','
          << FormatDouble(p.white_tau_min) << ',' << FormatDouble(p.white_tau_max) << ','
          << FormatDouble(p.rate_rw) << ',' << p.rate_rw_identified << ','
          << FormatDouble(p.rate_rw_tau_min) << ',' << FormatDouble(p.rate_rw_tau_max) << ','
          << FormatDouble(p.bias_instability) << ',' << p.bias_identified << ','
          << FormatDouble(p.adev_min) << ',' << FormatDouble(p.tau_min) << '\n';
      }
      file.Commit();
    }

    const double span = NsToSeconds(s.t.back() - s.t.front()) + dt;
    if (span < 3600.0)
      std::fprintf(stderr,
                   "seanav-allan: note: %.0f s of data reach tau = %.3g s only; the bias "
                   "instability and rate "
                   "random walk need an hour or more (static)\n",
                   span, c0.tau.back());
    std::printf("seanav-allan: %s, %zu samples at %.6g Hz (%.0f s), tau %.3g .. %.4g s\n\n",
                imu.c_str(), s.t.size(), 1.0 / dt, span, c0.tau.front(), c0.tau.back());
    std::printf("%-8s %-29s %-25s %-31s %s\n", "axis", "  N white noise", "  B bias instability",
                "  K rate random walk", "adev min at tau");
    for (std::size_t a = 0; a < 6; ++a) {
      const AllanParameters& p = params[a];
      const bool g = a < 3;
      const std::string n =
          g ? Cell(p.white, p.white * kRadToDeg * 60, p.white_identified, "deg/rt(h)")
            : Cell(p.white, p.white * 60, p.white_identified, "m/s/rt(h)");
      const std::string b =
          g ? Cell(p.bias_instability, p.bias_instability * kRadToDeg * 3600, p.bias_identified,
                   "deg/h")
            : Cell(p.bias_instability, p.bias_instability / kMg, p.bias_identified, "mg");
      const std::string k =
          g ? Cell(p.rate_rw, p.rate_rw * kRadToDeg * 3600 * 60, p.rate_rw_identified,
                   "deg/h/rt(h)")
            : Cell(p.rate_rw, p.rate_rw * 60 / kMg, p.rate_rw_identified, "mg/rt(h)");
      std::printf("%-8s %-29s %-25s %-31s %.3e at %.4g s\n", kAxes[a], n.c_str(), b.c_str(),
                  k.c_str(), p.adev_min, p.tau_min);
    }
    std::printf(
        "\nSI units: N rad/s/sqrt(Hz) | m/s^2/sqrt(Hz), B rad/s | m/s^2, K rad/s/sqrt(s) | "
        "m/s^2/sqrt(s).\n"
        "'<' marks an upper bound: the slope (-1/2 for N, 0 for B, +1/2 for K) is not reached in "
        "this log.\n\n");

    // The estimators take one value per sensor: the largest axis, so no axis is over-trusted.
    auto worst = [&](std::size_t a0, auto get, bool* ok) {
      double v = 0;
      *ok = true;
      for (std::size_t a = a0; a < a0 + 3; ++a) {
        bool id = false;
        const double x = get(params[a], &id);
        if (x >= v) v = x;
        *ok = *ok && id;
      }
      return v;
    };
    bool ok_gn, ok_an, ok_gk, ok_ak, ok_gb, ok_ab;
    auto get_n = [](const AllanParameters& p, bool* id) {
      *id = p.white_identified;
      return p.white;
    };
    auto get_k = [](const AllanParameters& p, bool* id) {
      *id = p.rate_rw_identified;
      return p.rate_rw;
    };
    auto get_b = [](const AllanParameters& p, bool* id) {
      *id = p.bias_identified;
      return p.bias_instability;
    };
    const double gn = worst(0, get_n, &ok_gn), an = worst(3, get_n, &ok_an);
    const double gk = worst(0, get_k, &ok_gk), ak = worst(3, get_k, &ok_ak);
    const double gb = worst(0, get_b, &ok_gb), ab = worst(3, get_b, &ok_ab);
    const char* bound =
        "   # not identified on every axis: an upper bound enters (the table; a longer log tells)";
    std::printf("# dataset.yaml, imu section (largest of the three axes; docs/allan.md)\n");
    std::printf("imu:\n  rate_hz: %.6g\n", 1.0 / dt);
    std::printf("  gyro_noise_rad_s_sqrt_hz: %.6g%s\n", gn,
                ok_gn ? "" : "   # not identified on every axis: an upper bound enters");
    std::printf("  accel_noise_m_s2_sqrt_hz: %.6g%s\n", an,
                ok_an ? "" : "   # not identified on every axis: an upper bound enters");
    std::printf("  gyro_bias_rw_rad_s2_sqrt_hz: %.6g%s\n", gk, ok_gk ? "" : bound);
    std::printf("  accel_bias_rw_m_s3_sqrt_hz: %.6g%s\n", ak, ok_ak ? "" : bound);
    std::printf(
        "  # bias instability (no key: the estimators model the bias as a random walk): gyro %s "
        "rad/s,"
        " accel %s m/s^2\n",
        Num(gb, ok_gb, "%.3g").c_str(), Num(ab, ok_ab, "%.3g").c_str());
    std::printf(
        "  # gyro_bias_sigma_rad_s, accel_bias_sigma_m_s2: the turn-on bias; not in one log "
        "(datasheet)\n");

    if (!vm.count("no-plot") &&
        !app::RunPlotScript("seanav-allan", "plot_allan.py", out, "allan.csv and the table stand."))
      status = 1;
  } catch (const std::exception& e) {
    std::cerr << "seanav-allan: " << e.what() << "\n";
    return 1;
  }
  return status;
}
