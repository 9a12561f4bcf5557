#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs every Debian 12 package luxplan needs (build, tests, GUI, reports, the clang-14
# sanitizer and fuzzing builds) and the tests' web-ifc from npm; a no-op when present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  clang-14 libclang-rt-14-dev llvm-14 clang-format-14
  libeigen3-dev libcgal-dev libopenmesh-dev libgmp-dev libmpfr-dev libboost-dev
  libembree-dev libtbb-dev
  libflann-dev liblz4-dev libnlopt-dev libnlopt-cxx-dev
  qtbase5-dev libqt5svg5-dev libvtk9-dev libvtk9-qt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  xvfb xauth libgl1-mesa-dri fonts-dejavu-core poppler-utils
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js and npm run the tests' independent IFC reader (web-ifc, tests/ifc_check). A machine
# that has them from elsewhere keeps its own (Debian's npm would conflict with it).
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  for p in nodejs npm; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
  done
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# web-ifc at the version the lock file pins, for the tests only.
checker="$(dirname "$0")/../tests/ifc_check"
if [ ! -f "$checker/node_modules/web-ifc/package.json" ] ||
   [ "$checker/package-lock.json" -nt "$checker/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in tests/ifc_check (web-ifc)"
  (cd "$checker" && npm ci --no-audit --no-fund --loglevel=error)
fi
