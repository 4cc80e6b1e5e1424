#!/usr/bin/env bash
# Installs every dependency from Debian packages, clang and libFuzzer for the fuzz harnesses included
# (idempotent: skips apt when all are present), then configures and builds THOR-cpp in Release into
# ./build.
#   ./setup.sh            install + build
#   THOR_BUILD_DIR=dir    build elsewhere;  THOR_CMAKE_ARGS="..." extra CMake arguments
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev libhdf5-dev
  libopenmpi-dev openmpi-bin
  gnuplot-nox
  pybind11-dev python3-dev python3-numpy python3-pytest python3-h5py
  clang libfuzzer-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir="${THOR_BUILD_DIR:-build}"
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release ${THOR_CMAKE_ARGS:-} >/dev/null
# only what the README's first command and the Python package need; ./test.sh builds the tests
cmake --build "$build_dir" -j"$(nproc)" --target thor_cli thor_python
echo "setup: built $build_dir/thor and $build_dir/python/thor"
