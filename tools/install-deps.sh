#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs every Debian 12 package luxplan needs (build, tests, GUI, reports, the clang-14
# sanitizer and fuzzing builds); a no-op when present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  clang-14 libclang-rt-14-dev llvm-14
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

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
