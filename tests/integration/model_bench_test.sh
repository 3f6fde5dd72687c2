#!/usr/bin/env bash
# ./alley bench model (tools/model/model_bench.sh): a runs-per-second line for every core, pinned,
# one for all cores, and the other policies' lines, each with a positive rate.
# Usage: model_bench_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
out="$("$1/tools/model/model_bench.sh" "$2" 20000)"
echo "$out"
rate='[1-9][0-9]* runs/s wall, *[1-9][0-9]* runs per CPU-second'
for core in $(seq 0 $(($(nproc) - 1))); do
  grep -Eq "^  (core $core|unpinned): nocomm +1 thread : +$rate" <<<"$out" || { echo "FAIL: no line for core $core"; exit 1; }
done
grep -Eq "^  all cores: nocomm +$(nproc) threads?: +$rate" <<<"$out" || { echo "FAIL: no all-cores line"; exit 1; }
for policy in random-c types state central; do
  grep -Eq "^  $policy +1 thread : +$rate" <<<"$out" || { echo "FAIL: no line for $policy"; exit 1; }
done
echo PASS
