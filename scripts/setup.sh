#!/usr/bin/env bash
# Shared by ./run and ./test: install what is missing (Debian 12, apt only), then
# configure and build with CMake (Release) into build/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# Debian packages that building and serving hexplan needs (./run installs only these).
RUN_PACKAGES=(cmake g++ make pkg-config libeigen3-dev nlohmann-json3-dev libcpp-httplib-dev
              libosmesa6-dev libpng-dev libstb-dev fonts-dejavu-core)
# Debian packages that only the tests need (./test installs these as well). Add a test
# tool's package here, one word each.
TEST_PACKAGES=(libgtest-dev chromium
               clang libclang-rt-14-dev  # clang: the libFuzzer targets of tests/fuzz (scripts/fuzz)
               iproute2                  # ss: the server's listen backlog (tests/http/attack_test.cpp)
               libopenmpi-dev openmpi-bin  # the sweep's MPI build and mpirun (tests/sweep, docs/sweep.md)
               ompl-demos sqlite3)       # ompl_benchmark_statistics and its database (tests/sweep)
# Commands the tests need, as COMMAND:PACKAGE. The package is installed only when the
# command is missing: a Node.js from elsewhere brings its own npm, which Debian's npm
# package would conflict with. Debian 12's nodejs (18.x) is enough (tests/e2e/package.json).
TEST_COMMANDS=(node:nodejs npm:npm)

# Installs the Debian packages named that are not installed yet, in one apt-get call.
need_apt() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  echo "hexplan: installing ${missing[*]}" >&2
  local sudo="" start=$SECONDS; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  # unsafe-io: dpkg skips its fsync per file (the unpacking takes a fraction of the time);
  # a power cut during the install could then leave a package half-written.
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    -o Dpkg::Options::=--force-unsafe-io "${missing[@]}" >/dev/null
  echo "hexplan: installed ${missing[*]} (and what they depend on) in $((SECONDS - start)) s" >&2
}

# The packages of the COMMAND:PACKAGE pairs whose command is missing.
packages_for_missing_commands() {
  local pair
  for pair in "$@"; do
    command -v "${pair%%:*}" >/dev/null 2>&1 || echo "${pair#*:}"
  done
}

# What ./run needs.
need_run_packages() {
  need_apt "${RUN_PACKAGES[@]}"
}

# What ./test needs: the run packages, the test packages and the test commands.
need_test_packages() {
  local cmd_packages
  mapfile -t cmd_packages < <(packages_for_missing_commands "${TEST_COMMANDS[@]}")
  need_apt "${RUN_PACKAGES[@]}" "${TEST_PACKAGES[@]}" "${cmd_packages[@]}"
  for pair in "${TEST_COMMANDS[@]}"; do
    command -v "${pair%%:*}" >/dev/null 2>&1 ||
      { echo "hexplan: ${pair%%:*} is still missing after installing ${pair#*:}" >&2; exit 1; }
  done
}

# build_hexplan [CMAKE_OPTION...] [-- TARGET...]: configures build/ (Release) with the
# options and builds the targets named (all of them when none is named), one job per core.
build_hexplan() {
  local options=() targets=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do options+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  for t in "$@"; do targets+=(--target "$t"); done
  local jobs start=$SECONDS; jobs=$(nproc 2>/dev/null || echo 2)
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${options[@]}" >/dev/null
  cmake --build build -j "$jobs" "${targets[@]}"
  echo "hexplan: configured and built ${*:-everything} in $((SECONDS - start)) s" >&2
}
