#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command for a new machine: install the Debian packages, build, and analyse the shipped
# apartment sample. Extra arguments go to `luxplan analyze`. The exit status is luxplan's: 3
# says that some room fails its requirements (several of the apartment's do), not that the run
# failed.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
status=0
build/release/src/cli/luxplan analyze data/apartment/apartment.luxplan.json "$@" || status=$?
if [ "$status" -eq 3 ]; then
  echo "setup-and-run: done; exit status 3: at least one room fails its requirements (see the table)"
fi
exit "$status"
