#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command for a new machine: install the Debian packages, build, and analyse the shipped
# apartment sample. Extra arguments go to `luxplan analyze`.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
exec build/release/src/cli/luxplan analyze data/apartment/apartment.luxplan.json "$@"
