#!/usr/bin/env bash
# Installs every Debian package gaitproof needs to build, test and run.
# The package list lives here and nowhere else.
# Optional: GAITPROOF_WITH_MUJOCO=1 also installs MuJoCo (libmujoco-dev, with libqhull-dev that
# its CMake package needs) for the MuJoCo peer in bench_gtx3 (plants/gtx3/README.md).
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libsimbody-dev libsundials-dev liburdfdom-dev
  catch2 libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libsqlite3-dev sqlite3
  librandom123-dev libboost-math-dev libfmt-dev
  libopenmpi-dev openmpi-bin
  libpagmo-dev libopenturns-dev
  chromium libxml2-utils
  clang-14 libclang-rt-14-dev
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pandas python3-pytest
  python3-matplotlib jupyter-nbconvert python3-ipykernel
)
if [ "${GAITPROOF_WITH_MUJOCO:-0}" = "1" ]; then
  PACKAGES+=(libmujoco-dev libqhull-dev)
fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
