#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan) and runs each for a
# bounded time on its corpus. Usage: scripts/fuzz.sh [BUILD_DIR] [SECONDS_PER_TARGET]
# New inputs go to BUILD_DIR/fuzz-corpus (the committed corpus is only read); a crash
# leaves its input in BUILD_DIR/fuzz-artifacts and fails the run: add it to
# tests/fuzz/corpus/<target>/ with the fix, where the corpus replay tests keep it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-fuzz}
seconds=${2:-${OMNIPROF_FUZZ_SECONDS:-20}}
CC=clang CXX=clang++ OMNIPROF_TARGET=fuzzers bash "$root/scripts/build.sh" "$build" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOMNIPROF_FUZZ=ON -DOMNIPROF_BUILD_PYTHON=OFF -DOMNIPROF_BUILD_BENCHMARKS=OFF
mkdir -p "$build/fuzz-artifacts"
status=0
for corpus in "$root"/tests/fuzz/corpus/*/; do
  name=$(basename "$corpus")
  work="$build/fuzz-corpus/$name"
  mkdir -p "$work"
  echo "=== fuzz_$name for ${seconds}s"
  if ! ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "$build/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$name-" \
      "$work" "$corpus" 2>"$build/fuzz-$name.log"; then
    echo "fuzz_$name FAILED: see $build/fuzz-$name.log and $build/fuzz-artifacts/"
    tail -40 "$build/fuzz-$name.log"
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/fuzz-$name.log" | tr '\n' ' '
    echo
  fi
  # A crashed target skips its own clean-up of the /dev/shm folder its inputs go to.
  for dir in /dev/shm/omniprof-fuzz-*; do
    if [ -d "$dir" ] && ! kill -0 "${dir##*-}" 2> /dev/null; then rm -rf "$dir"; fi
  done
done
exit $status
