#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The fast reader tests (core_tests and fuzz_regression_tests, ctest label "reader") under
# AddressSanitizer and UndefinedBehaviorSanitizer: the dev-asan preset (clang-14, build/asan,
# ccache when present). Transport, optimize, GUI and VTK targets are not built.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${LUXPLAN_JOBS:-2}"
# Paths relative to the checkout in ccache's keys, so a fresh clone elsewhere hits the cache.
export CCACHE_BASEDIR="$PWD"
start=$SECONDS
if [ ! -f build/asan/build.ninja ]; then
  cmake --preset dev-asan >/dev/null
fi
cmake --build --preset dev-asan -j"$jobs"
built=$SECONDS
ctest --preset dev-asan -j"$jobs"
echo "asan-test: build $((built - start)) s, tests $((SECONDS - built)) s"
