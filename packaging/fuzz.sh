#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with Debian's clang (AddressSanitizer and UBSan on) and
# runs each from its seed corpus in the tree. A crash, a sanitizer report or a leak fails the run and
# leaves the input as build-fuzz/TARGET-crash-*. Prints executions per target.
# usage: packaging/fuzz.sh [SECONDS_PER_TARGET]
#   without SECONDS (the test suite): 200,000 executions per target from a fixed seed, so a run is
#   repeatable and CI fails only for a new finding in the code, not by the luck of the draw;
#   with SECONDS: that long per target from a random seed, for open-ended fuzzing.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ge 1 ]; then budget=(-max_total_time="$1"); what="in $1 s"; else budget=(-seed=1 -runs=200000); what="(seed 1)"; fi
launcher=(); command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S tests/fuzz -B build-fuzz -G Ninja "${launcher[@]}" >/dev/null
cmake --build build-fuzz -j "$(nproc)"
status=0
for target in dicom volume_header journal recipe numbers manifest; do
  work=$(mktemp -d)
  cp tests/fuzz/corpus/$target/* "$work"/
  if build-fuzz/fuzz_$target "${budget[@]}" -print_final_stats=1 -artifact_prefix="build-fuzz/$target-" \
       "$work" > "build-fuzz/$target.log" 2>&1; then
    echo "fuzz_$target: $(grep -o 'number_of_executed_units: [0-9]*' "build-fuzz/$target.log" | cut -d' ' -f2) executions $what, nothing found"
  else
    echo "fuzz_$target FAILED:"; grep -E "ERROR|SUMMARY|runtime error" "build-fuzz/$target.log" | head -5
    status=1
  fi
  rm -rf "$work"
done
exit $status
