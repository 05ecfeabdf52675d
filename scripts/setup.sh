#!/usr/bin/env bash
# Installs exactly the Debian 12 packages handeye needs and builds it in
# Release into ./build. Safe to run again: apt-get skips what is there and
# the build is incremental.
#
#   bash scripts/setup.sh            # install + build
#   HANDEYE_NO_INSTALL=1 bash scripts/setup.sh   # build only
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  cmake g++ make
  libeigen3-dev libceres-dev libgflags-dev libgoogle-glog-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # SHA-256 (libcrypto) and XML (ViSP camera files).
  libssl-dev libtinyxml2-dev
  # URDF robot models.
  liburdfdom-dev
  # Only the OpenCV modules the project links.
  libopencv-core-dev libopencv-imgproc-dev libopencv-calib3d-dev
  # ChArUco and ArUco / AprilTag markers: the contrib `aruco` module (the
  # package pulls in every OpenCV module's headers, imgcodecs among them;
  # the project links only the four above and aruco).
  libopencv-contrib-dev
  # PNG and JPEG image files (io/vision/image_file), read and written
  # without OpenCV's imgcodecs and the hundred libraries it loads.
  libpng-dev libjpeg62-turbo-dev
  # TIFF, WebP, BMP (stb_image) and PBM / PGM / PPM (libnetpbm) image files.
  libtiff-dev libwebp-dev libstb-dev libnetpbm-dev
  # The Python module (build/python/handeye) and its tests, which compare
  # with OpenCV's Python bindings and read result.yaml with PyYAML.
  pybind11-dev python3-dev python3-numpy python3-pytest python3-yaml
  python3-opencv
)

if [ -z "${HANDEYE_NO_INSTALL:-}" ]; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${PACKAGES[@]}"
fi

BUILD_DIR="${HANDEYE_BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${HANDEYE_CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" -j"${HANDEYE_JOBS:-2}"
