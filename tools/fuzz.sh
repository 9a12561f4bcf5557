#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fuzzes one reader with libFuzzer (ASan + UBSan) in build/fuzz (clang-14, ccache when present).
#   tools/fuzz.sh TARGET SECONDS   build fuzz_TARGET, fuzz for SECONDS, print one summary line
#   tools/fuzz.sh list             the targets
#   tools/fuzz.sh triage TARGET    reproduce each saved finding: kind and top frames, grouped
# The working corpus (build/fuzz/work/TARGET) starts from tests/fuzz/corpus/TARGET plus the
# ../shared/data files of that format and grows from run to run; crash, timeout, OOM and leak
# inputs go to build/fuzz/findings/TARGET, libFuzzer's log to build/fuzz/logs/TARGET.log.
# LUXPLAN_JOBS (default 2) bounds the build; LUXPLAN_FUZZ_FORK=0 stops at the first finding
# instead of carrying on past crashes (libFuzzer's -fork=1 -ignore_crashes=1 ...).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"

# target  max_len (bytes; the largest seed that should fit whole)
targets=(
  "ies 20000"
  "ldt 8192"
  "obj 8192"
  "plan 16384"
  "project 4096"
  "luminaires 4096"
  "step 16384"
  "ifc 131072"
  "probes 4096"
)

usage() {
  echo "usage: tools/fuzz.sh TARGET SECONDS | list | triage TARGET" >&2
  exit 2
}

maxLenOf() {
  local entry
  for entry in "${targets[@]}"; do
    if [ "${entry%% *}" = "$1" ]; then
      echo "${entry#* }"
      return 0
    fi
  done
  echo "tools/fuzz.sh: unknown target '$1' (tools/fuzz.sh list)" >&2
  exit 2
}

[ $# -ge 1 ] || usage
if [ "$1" = "list" ]; then
  for entry in "${targets[@]}"; do echo "${entry%% *}"; done
  exit 0
fi

build="$root/build/fuzz"
shared="$root/../shared/data"
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
if command -v llvm-symbolizer-14 >/dev/null; then
  export ASAN_SYMBOLIZER_PATH="${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14)}"
fi

configureAndBuild() {
  local target="$1"
  # Paths relative to the checkout in ccache's keys, so a fresh clone elsewhere hits the cache.
  export CCACHE_BASEDIR="$root"
  if [ ! -f "$build/build.ninja" ]; then
    command -v clang++-14 >/dev/null || {
      echo "tools/fuzz.sh: clang++-14 not found (Debian: apt-get install clang-14 libclang-rt-14-dev)" >&2
      exit 1
    }
    mkdir -p "$root/build"
    # The "fuzz" preset: -O1 -g with assertions on, so Eigen's and CGAL's checks stay armed.
    cmake --preset fuzz \
      >"$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
  fi
  cmake --build "$build" -j"${LUXPLAN_JOBS:-2}" --target "fuzz_$target" >"$build/build-$target.log" 2>&1 ||
    { tail -50 "$build/build-$target.log" >&2; exit 1; }
}

# The shared files of a target's format; an OBJ gets its MTL after the harness's separator line.
addSharedFiles() {
  local target="$1" work="$2" file
  case "$target" in
    ies) for file in "$shared"/ies/*; do cp -n "$file" "$work/shared-$(basename "$file")"; done ;;
    ldt) for file in "$shared"/ldt/*.ldt; do cp -n "$file" "$work/shared-$(basename "$file")"; done ;;
    step | ifc) for file in "$shared"/ifc/*.ifc; do cp -n "$file" "$work/shared-$(basename "$file")"; done ;;
    obj)
      for file in "$shared"/obj/*.obj; do
        local mtl="${file%.obj}.mtl" out="$work/shared-$(basename "$file")"
        [ -e "$out" ] && continue
        { sed -E 's/^mtllib .*/mtllib fuzz.mtl/' "$file"
          if [ -f "$mtl" ]; then printf '\n#luxplan-fuzz-mtl\n'; cat "$mtl"; fi; } >"$out"
      done
      ;;
  esac
  chmod u+w "$work"/* 2>/dev/null || true
}

countFindings() {
  find "$1" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) |
    wc -l
}

# One line per frame of a report's stack, without the sanitizer, libFuzzer and C++ runtime frames:
# "function file:line", template and argument lists dropped.
topFrames() {
  grep -E '^ +#[0-9]+ 0x' |
    grep -vE ' in (__sanitizer|__asan|__ubsan|__lsan|fuzzer::|__cxa|std::terminate|abort|raise|__pthread|__GI_|__libc|malloc|calloc|realloc|free|operator new|operator delete)| \(/lib/x86_64' |
    perl -pe 's/^ +#\d+ 0x[0-9a-f]+ in //; s/\(anonymous namespace\)/{anon}/g; s/(<(?:[^<>]++|(?1))*>)//g;
              s/(\((?:[^()]++|(?1))*\))//g; s/ \(BuildId: [0-9a-f]+\)//; s#\S*/(src|tests|transport|optimize)/#$1/#; s#/usr/include/##' |
    head -"${1:-5}"
}

if [ "$1" = "triage" ]; then
  [ $# -eq 2 ] || usage
  target="$2"
  maxLenOf "$target" >/dev/null
  configureAndBuild "$target"
  findings="$build/findings/$target"
  # A scratch directory of this run's own: another run of tools/fuzz.sh may be going on beside it.
  tmp="$build/tmp/triage-$target-$$"
  mkdir -p "$tmp"
  shopt -s nullglob
  # kind <TAB> frames <TAB> file <TAB> example message; grouped by kind and frames.
  for file in "$findings"/crash-* "$findings"/timeout-* "$findings"/oom-* "$findings"/leak-*; do
    report=$(TMPDIR="$tmp" timeout 120 "$build/tests/fuzz/fuzz_$target" -timeout=10 \
      -rss_limit_mb=4096 "$file" 2>&1 || true)
    kind=$(grep -m1 -oE "terminate called after throwing an instance of '[^']+'|ERROR: AddressSanitizer: [a-z-]+|ERROR: LeakSanitizer: [a-z ]+|runtime error: [a-z ]+|ERROR: libFuzzer: (timeout|out-of-memory)|[A-Za-z_./]+:[0-9]+: check failed|Assertion .* failed" <<<"$report" ||
      echo "did not reproduce")
    kind=${kind#terminate called after throwing an instance of }
    message=$(grep -m1 -E "what\(\):|runtime error:|check failed|Assertion" <<<"$report" | cut -c1-160 || true)
    frames=$(topFrames 5 <<<"$report" | paste -sd'|')
    printf '%s\t%s\t%s\t%s\n' "$kind" "$frames" "$(basename "$file")" "$message"
  done | sort -t$'\t' -k1,2 | awk -F'\t' '
    { key = $1 FS $2
      if (key != last) { n++; printf "== %d: %s\n   example: %s\n   %s\n   frames:\n", n, $1, $3, $4
                         f = $2; gsub(/\|/, "\n     ", f); printf "     %s\n", f; last = key }
      else printf "   also: %s\n", $3 }'
  rm -rf "$tmp"
  exit 0
fi

[ $# -eq 2 ] || usage
target="$1"
seconds="$2"
maxLen=$(maxLenOf "$target")
[[ "$seconds" =~ ^[0-9]+$ ]] || usage

configureAndBuild "$target"

work="$build/work/$target"
findings="$build/findings/$target"
logs="$build/logs"
# This run's own scratch directory: a second tools/fuzz.sh running beside this one (another
# target) must not lose its scratch files when this one cleans up. Sharing build/fuzz/tmp did
# exactly that, and each loss showed as a "deadly signal" finding that never reproduced.
tmp="$build/tmp/$target-$$"
mkdir -p "$work" "$findings" "$logs" "$tmp"
cp -n "$root/tests/fuzz/corpus/$target"/* "$work"/ 2>/dev/null || true
addSharedFiles "$target" "$work"
before=$(countFindings "$findings")

dict=()
[ -f "$root/tests/fuzz/$target.dict" ] && dict=(-dict="$root/tests/fuzz/$target.dict")
keepGoing=()
if [ "${LUXPLAN_FUZZ_FORK:-1}" != "0" ]; then
  keepGoing=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
fi

log="$logs/$target.log"
# Each input's scratch directory lies under $tmp (a crashed run cannot remove its own).
set +e
TMPDIR="$tmp" "$build/tests/fuzz/fuzz_$target" "$work" "${dict[@]}" "${keepGoing[@]}" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len="$maxLen" \
  -artifact_prefix="$findings/" -print_final_stats=1 </dev/null >"$log" 2>&1
status=$?
set -e
rm -rf "$tmp"

# The last status line: "#N: cov: C ft: F ... time: Ts" (fork) or "#N DONE cov: C ft: F ...".
stats=$(grep -E '^#[0-9]+:?[[:space:]].*cov: ' "$log" | tail -1 || true)
execs=$(sed -nE 's/^#([0-9]+).*/\1/p' <<<"$stats")
cov=$(sed -nE 's/.*cov: ([0-9]+).*/\1/p' <<<"$stats")
ft=$(sed -nE 's/.*ft: ([0-9]+).*/\1/p' <<<"$stats")
elapsed=$(sed -nE 's/.* time: ([0-9]+)s.*/\1/p' <<<"$stats")
if [ ${#keepGoing[@]} -eq 0 ]; then  # (in fork mode the stat:: lines are the inner runs')
  final=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$log" | tail -1)
  [ -n "$final" ] && execs="$final"
fi
# Fork mode's exec/s is its last job's; the whole run's rate is executions over its time.
if [ -n "$execs" ] && [ -n "$elapsed" ] && [ "$elapsed" -gt 0 ]; then
  rate=$((execs / elapsed))
else
  rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+)/\1/p' "$log" | tail -1)
fi
after=$(countFindings "$findings")
echo "fuzz $target: ${seconds} s, ${execs:-?} execs, ${rate:-?} exec/s, cov ${cov:-?}, ft ${ft:-?}," \
  "findings $((after - before)) new ($after in build/fuzz/findings/$target), libFuzzer exit $status, log build/fuzz/logs/$target.log"
