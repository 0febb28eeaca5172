#!/usr/bin/env bash
# Installs every build and test dependency of rtcal from Debian 12's archive.
#
# Idempotent: packages already installed are left alone, and when everything is present the script
# touches nothing (no `apt-get update`, no install). Needs root for the install step, as CI has.
set -euo pipefail

# One line per dependency; see ../shared/notes/deps.md for how CMake finds each.
packages=(
  build-essential cmake pkg-config ninja-build
  libeigen3-dev        # Eigen 3.4
  libceres-dev         # Ceres 2.1 (pulls glog, gflags, SuiteSparse)
  libopencv-dev        # OpenCV 4.6: core imgproc imgcodecs calib3d
  libopencv-contrib-dev # OpenCV 4.6's aruco (ChArUco calibration boards)
  libapriltag-dev      # apriltag 3.3
  libgeographiclib-dev # GeographicLib 2.1
  libusb-1.0-0-dev     # libusb 1.0.26
  umockdev libumockdev-dev # USB device emulation for the capture tests
  libgtest-dev libgmock-dev # GoogleTest 1.12
  libbenchmark-dev     # Google Benchmark 1.7
  libyaml-cpp-dev      # project and calibration files
  nlohmann-json3-dev   # results.json
  libcli11-dev         # command-line parsing in apps/
  libfmt-dev           # message formatting
  libbz2-dev           # bzip2-compressed BAL problems
  libtinyxml2-dev      # tinyxml2 9: Agisoft Metashape's camera calibration XML
  clang-14 libclang-rt-14-dev llvm-14 # the fuzz preset: clang, libFuzzer, llvm-symbolizer
  locales              # de_DE.UTF-8, for the test that numbers ignore a comma-decimal locale
)

# The comma-decimal locale the locale test runs under (generated once; the package has the data).
test_locale=de_DE.UTF-8
has_test_locale() { locale -a 2>/dev/null | grep -qiE '^de_DE\.utf-?8$'; }

missing=()
for pkg in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if ((${#missing[@]} == 0)) && has_test_locale; then
  echo "setup-debian: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if ((EUID != 0)); then
  command -v sudo >/dev/null || { echo "setup-debian: run as root (or install sudo)" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
if ((${#missing[@]} > 0)); then
  echo "setup-debian: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
if ! has_test_locale; then
  echo "setup-debian: generating the ${test_locale} locale"
  # -c: go on past warnings (its exit status is then 1, although the locale was made).
  "${sudo_cmd[@]}" localedef -i de_DE -c -f UTF-8 "${test_locale}" || has_test_locale
fi
