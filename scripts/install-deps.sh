#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs every Debian 12 package OmniProf needs to build, test and run.
# Idempotent: apt-get skips what is already installed.
set -euo pipefail
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  clang-format clang-tidy
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  nlohmann-json3-dev libyaml-cpp-dev libfmt-dev libeigen3-dev libcli11-dev
  libopencv-dev libopencv-contrib-dev fonts-dejavu-core libceres-dev libproj-dev
  libglib2.0-dev libusb-1.0-0-dev libaravis-dev aravis-tools
  libboost-dev libboost-system-dev
  python3 python3-dev python3-numpy python3-pytest python3-matplotlib pybind11-dev
  python3-dask python3-distributed
  util-linux iproute2
  clang libclang-rt-14-dev
  chromium
  python3-open3d pcl-tools
)
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${packages[@]}"
# Node.js and npm for the Node reader tests (tests/node): Debian's, unless a Node.js that
# brings its own npm is installed already (Debian's npm package conflicts with that one).
if ! command -v npm >/dev/null; then
  $SUDO apt-get install -y --no-install-recommends nodejs npm
fi
