// seanav-import: a real log (raw IMU CSV with its mapping, RTKLIB .tag and .pos) into a seanav
// data set, with a report of everything read, dropped and why (docs/logs.md).
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "app_common.h"
#include "seanav/core/atomic_file.h"
#include "seanav/core/dataset.h"
#include "seanav/logs/import.h"
#include "seanav/logs/kfgins.h"

namespace po = boost::program_options;
using namespace seanav;
namespace fs = std::filesystem;

namespace {

// LOG as a name: data/logs/LOG/import.yaml (data/ found as the other programs find it); as a
// path: that file.
std::string FindConfig(const std::string& log) {
  return logs::FindImportConfig(log, app::DataDirs("logs"));
}

std::string ListLogs() {
  std::string list;
  for (const std::string& n : logs::ListImportConfigs(app::DataDirs("logs")))
    list += (list.empty() ? "" : ", ") + n;
  return list.empty() ? "(none found)" : list;
}

}  // namespace

int main(int argc, char** argv) {
  std::string log, out, log_dir, truth;
  double offset = 0.0;
  int gps_week = -1;
  po::options_description opts(
      "seanav-import: a real log into a seanav data set (docs/logs.md)\n\n"
      "Usage: seanav-import LOG --out DIR [--log-dir DIR] [--imu-time-offset S]\n"
      "       seanav-import KF-GINS.yaml --out DIR [--truth FILE.nav] [--gps-week W] [--log-dir "
      "DIR]\n\n"
      "LOG is an import config (YAML: the IMU CSV and its mapping file, the .tag file or the\n"
      "IMU's GPST start, the RTKLIB .pos file, the mounting, the time offset and the IMU noise),\n"
      "or the name of one shipped in data/logs/ (data/logs/LOG/import.yaml). Writes the data\n"
      "set to DIR (dataset.yaml, imu.csv, gnss.csv; a failed import leaves DIR as it was) and\n"
      "DIR/import_report.txt, and prints the report: rows read and dropped (repeated rows, an\n"
      "incomplete last line, GNSS epochs by quality flag and outside the IMU's span), the IMU\n"
      "stamps' steps (jitter, gaps), the GPST of t = 0, and a levelling check of the mounting.\n"
      "The data set's initial attitude is levelled from the first seconds with the config's\n"
      "yaw; see docs/logs.md for starting without a heading.\n\n"
      "A KF-GINS / OB_GINS configuration file (one with `imupath`) is read as KF-GINS reads it:\n"
      "its IMU increments and GNSS files, initial state, noise and lever arm; --truth adds the\n"
      ".nav truth, --gps-week gives the week of the files' seconds of week (else the .nav's).\n\n"
      "Options");
  opts.add_options()("help,h", "print this help")("version", "print the version")(
      "log", po::value(&log), "import config or shipped log name (positional)")(
      "out,o", po::value(&out), "output data set folder (replaced if it exists)")(
      "log-dir", po::value(&log_dir), "folder of the log's files, instead of the config's log_dir")(
      "imu-time-offset", po::value(&offset),
      "s added to the IMU stamps instead of the config's imu.time_offset_s")(
      "truth", po::value(&truth), "KF-GINS: the .nav truth file (IMU position, NED, ZYX)")(
      "gps-week", po::value(&gps_week), "KF-GINS: GPS week of the files' seconds of week");
  po::positional_options_description pos;
  pos.add("log", 1);
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-import", argc, argv, opts, &vm, &pos); rc >= 0)
    return rc;
  if (log.empty() || out.empty()) {
    std::cerr << "seanav-import: give LOG and --out DIR (see seanav-import --help)\n";
    return 2;
  }
  const std::string config_path = FindConfig(log);
  if (config_path.empty()) {
    std::cerr << "seanav-import: no import config '" << log
              << "' (a file, or a name in data/logs/: " << ListLogs() << ")\n";
    return 2;
  }
  // Written beside DIR first, then moved into place: a failure leaves DIR as it was.
  auto write = [&](const Dataset& d, const std::vector<std::string>& lines) {
    const fs::path target = fs::absolute(out).lexically_normal();
    const fs::path tmp = target.string() + ".importing";
    const fs::path old = target.string() + ".replaced";
    fs::remove_all(tmp);
    WriteDataset(d, tmp.string());
    std::string text = "seanav-import " + config_path + "\n";
    for (const std::string& l : lines) text += l + "\n";
    WriteFileAtomically((tmp / "import_report.txt").string(), text);
    fs::remove_all(old);
    if (fs::exists(target)) fs::rename(target, old);
    fs::rename(tmp, target);
    fs::remove_all(old);
    std::printf("seanav-import: %s -> %s\n", config_path.c_str(), target.c_str());
    for (const std::string& l : lines) std::printf("%s\n", l.c_str());
    std::printf("data set: %zu IMU rows, %zu GNSS fixes, %.1f s\n", d.imu.size(), d.gnss.size(),
                d.imu.empty() ? 0.0 : NsToSeconds(d.imu.back().t));
  };
  try {
    bool kfgins = false;
    try {
      kfgins = static_cast<bool>(YAML::LoadFile(config_path)["imupath"]);
    } catch (const YAML::Exception&) {  // the readers below say what is wrong with it
    }
    if (kfgins) {
      logs::KfGinsConfig k = logs::ReadKfGinsConfig(config_path, truth);
      if (vm.count("gps-week")) k.options.gps_week = gps_week;
      if (vm.count("log-dir")) {
        k.files.imu = (fs::path(log_dir) / fs::path(k.files.imu).filename()).string();
        k.files.gnss = (fs::path(log_dir) / fs::path(k.files.gnss).filename()).string();
      }
      logs::KfGinsReport rep;
      const Dataset d = logs::KfGinsToDataset(k.files, k.options, &rep);
      std::vector<std::string> lines = k.notes;
      for (const std::string& l : rep.Lines()) lines.push_back(l);
      write(d, lines);
      return 0;
    }
    logs::ImportConfig config = logs::ReadImportConfig(config_path);
    if (vm.count("log-dir")) config.log_dir = fs::absolute(log_dir).string();
    if (vm.count("imu-time-offset")) config.imu_time_offset_s = offset;
    for (const std::string& p : {config.ImuPath(), config.GnssPath()}) {
      if (!fs::exists(p)) {
        std::cerr << "seanav-import: " << p << " does not exist (the log's files are not "
                  << "shipped with seanav; give their folder with --log-dir)\n";
        return 3;
      }
    }
    logs::ImportReport report;
    const Dataset d = logs::ImportLog(config, &report);  // fills the report: before its Lines()
    write(d, report.Lines());
  } catch (const std::exception& e) {
    std::cerr << "seanav-import: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
