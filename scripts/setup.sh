#!/usr/bin/env bash
# Shared by ./run and ./test: install what is missing (Debian 12, apt only), then
# configure and build with CMake (Release) into build/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# Debian packages the build and the tests need. Only the missing ones are installed.
APT_PACKAGES=(cmake g++ make pkg-config libeigen3-dev nlohmann-json3-dev libcpp-httplib-dev
              libosmesa6-dev libpng-dev libgtest-dev libstb-dev fonts-dejavu-core)
# Test only (issue 13): the libFuzzer targets of tests/fuzz (scripts/fuzz).
APT_PACKAGES+=(clang libclang-rt-14-dev)

need_apt() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "hexplan: installing ${missing[*]}" >&2
    local sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

# Installs a package only when its command is missing (Node.js may come with its own npm,
# which Debian's npm package would conflict with).
need_cmd() {
  local cmd=$1 pkg=$2
  command -v "$cmd" >/dev/null 2>&1 || need_apt "$pkg"
}

build_hexplan() {
  local jobs; jobs=$(nproc 2>/dev/null || echo 2)
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build build -j "$jobs"
}
