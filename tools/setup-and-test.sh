#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command for a new machine: install the Debian packages, check the sources' format, build,
# and run every test; then the reader tests again under ASan and UBSan (tools/asan-test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/check-format.sh
tools/build.sh
ctest --test-dir build/release --output-on-failure -j"${LUXPLAN_JOBS:-2}"
tools/asan-test.sh
