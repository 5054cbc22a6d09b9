#!/usr/bin/env bash
# Installs every Debian package gaitproof needs to build, test and run.
# The package list lives here and nowhere else.
# MuJoCo (libmujoco-dev, with libqhull-dev that its CMake package needs) is installed too, for
# plant gtx3_mujoco and bench_gtx3's MuJoCo peer (docs/plants.md §3); GAITPROOF_WITH_MUJOCO=0
# leaves it out (the build then says so and builds and tests everything else).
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
if [ "${GAITPROOF_WITH_MUJOCO:-1}" = "1" ]; then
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
# node and npm for the replay page (docs/replay.md): Debian's, unless a node with npm is there.
if ! command -v npm > /dev/null 2>&1; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
# The replay page's libraries (three.js, urdf-loader, uPlot, the bundler and the browser-test
# driver), pinned by web/package-lock.json: the build inlines them into the page (docs/replay.md).
# Installed again only when the lock file changed since the last install.
web="$(dirname "$0")/../web"
if ! cmp -s "$web/package-lock.json" "$web/node_modules/.gaitproof-installed-lock" 2> /dev/null; then
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.gaitproof-installed-lock) ||
    echo "WARNING: npm ci in web/ failed: the build goes on without the replay page (docs/replay.md §5)"
fi
