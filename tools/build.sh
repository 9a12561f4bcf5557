#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Configures and builds luxplan (Release, Ninja, ccache when present) in build/release.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${LUXPLAN_JOBS:-2}"
# Paths relative to the checkout in ccache's keys, so a fresh clone elsewhere hits the cache.
export CCACHE_BASEDIR="$PWD"
if [ ! -f build/release/build.ninja ]; then
  cmake --preset release >/dev/null
fi
cmake --build build/release -j"$jobs"
