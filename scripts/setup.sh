#!/usr/bin/env bash
# Installs the Debian 12 (bookworm) packages seanav builds, tests and plots with.
# Idempotent: a quiet no-op when everything is present. Run as root (or with sudo available).
# Usage: scripts/setup.sh [--fuzz]
#   --fuzz  also clang, libFuzzer and the LLVM coverage tools, for the fuzz preset
#           (scripts/fuzz.sh, docs/testing.md); the normal build and CI do not need them.
set -euo pipefail
fuzz=0
case "${1:-}" in
  "") ;;
  --fuzz) fuzz=1 ;;
  -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "setup.sh: unknown argument $1 (usage: setup.sh [--fuzz])" >&2; exit 2 ;;
esac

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
# The sanitize preset (CI's sanitizer stage) needs nothing more: GCC's ASan and UBSan runtimes
# (libasan8, libubsan1) come with build-essential.
if [ $fuzz -eq 1 ]; then
  PACKAGES+=(
    clang libclang-rt-14-dev                           # clang 14 and libFuzzer (-fsanitize=fuzzer)
    llvm-14                                            # llvm-profdata-14, llvm-cov-14 (fuzz.sh --coverage)
  )
fi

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
