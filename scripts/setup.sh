#!/usr/bin/env bash
# Installs the Debian 12 (bookworm) packages seanav builds, tests and plots with.
# Idempotent: a quiet no-op when everything is present. Run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config         # compiler and build tools
  clang-format git                                     # the format check (scripts/check_format.sh)
  libeigen3-dev libceres-dev                           # Eigen 3.4, Ceres 2.1
  libboost-dev libboost-program-options-dev            # Boost 1.74 (command lines)
  libyaml-cpp-dev                                      # scenario and data set files
  nlohmann-json3-dev                                   # seanav-bench's results.json
  parallel                                             # sharded benchmark runs (and their test)
  libgtest-dev libgmock-dev libbenchmark-dev           # tests and speed benchmarks
  libgeographiclib-dev                                 # independent oracle for the Earth model (tests)
  python3 python3-numpy python3-matplotlib             # plots (always /usr/bin/python3)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup.sh: run as root or install sudo" >&2; exit 1; }
  SUDO=sudo
fi
echo "seanav setup: installing ${missing[*]}"
log=$(mktemp)
if ! { $SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q \
         --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  tail -n 30 "$log" >&2
  echo "setup.sh: apt-get failed (full log: $log)" >&2
  exit 1
fi
rm -f "$log"
