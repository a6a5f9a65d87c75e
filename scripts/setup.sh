#!/usr/bin/env bash
# Installs what the build, the tests and the examples need (Debian packages, only when missing),
# then configures and builds pcl_decoration in Release into ./build (or $BUILD_DIR).
#   bash scripts/setup.sh packages    # the packages only (scripts/test.sh starts other builds then)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ make pkg-config libpcl-dev libgtest-dev googletest libeigen3-dev libboost-dev
          libflann-dev xvfb xauth pybind11-dev python3-dev)  # the last two: the Python module
# The test command (PCL_DECORATION_TESTS=1) also checks the outputs in the viewers of the field,
# the API reference and the formatting, and runs the Python module and its Open3D example.
[ "${PCL_DECORATION_TESTS:-0}" = 0 ] || packages+=(cloudcompare python3-open3d python3-numpy doxygen clang-format parallel strace)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

[ "${1:-}" = packages ] && exit 0

build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-}
cmake --build "$build_dir" -j "$jobs"
