#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Checks that every C++ source is as clang-format-14 writes it (.clang-format); --fix rewrites
# them. tools/setup-and-test.sh (and so CI) runs the check first.
set -euo pipefail
cd "$(dirname "$0")/.."
format=clang-format-14
if ! command -v "$format" > /dev/null; then
  echo "check-format: $format not found (Debian: apt-get install clang-format-14)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cpp' '*.h' | grep -v '^tests/fuzz/\(corpus\|regressions\)/')
if [ "${1:-}" = "--fix" ]; then
  "$format" -i "${files[@]}"
  echo "check-format: ${#files[@]} files formatted"
  exit 0
fi
if ! "$format" --dry-run -Werror "${files[@]}" 2> /tmp/check-format.$$; then
  grep -o '^[^:]*\.\(cpp\|h\)' /tmp/check-format.$$ | sort -u | sed 's/^/check-format: not formatted: /' >&2
  rm -f /tmp/check-format.$$
  echo "check-format: run tools/check-format.sh --fix" >&2
  exit 1
fi
rm -f /tmp/check-format.$$
echo "check-format: ${#files[@]} files as clang-format-14 writes them"
