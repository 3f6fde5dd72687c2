#!/usr/bin/env bash
# The Monte Carlo runner's speed (./alley bench, ./alley bench model): one-vs-one NOCOMM runs per
# second of one thread pinned to each core in turn (the cores of a machine can differ), then of one
# thread per core; then the other policies' on one thread and on all.
# Usage: tools/model/model_bench.sh BUILD_DIR [RUNS_PER_CORE]   (default 2000000)
set -euo pipefail
build="${1:?usage: model_bench.sh BUILD_DIR [RUNS_PER_CORE]}"
runs="${2:-2000000}"
model="$build/tools/model/alley-model"
cores="$(nproc)"

echo "== game model: one-vs-one NOCOMM Monte Carlo runs per second (alley-model --bench), per core and all cores"
for core in $(seq 0 $((cores - 1))); do
  if command -v taskset >/dev/null; then
    taskset -c "$core" "$model" --bench --runs "$runs" --policy nocomm -j 1 | sed -n "s/^  /  core $core: /p"
  else
    "$model" --bench --runs "$runs" --policy nocomm -j 1 | sed -n 's/^  /  unpinned: /p'
  fi
done
"$model" --bench --runs "$((runs * cores))" --policy nocomm -j "$cores" | sed -n '/threads:/s/^  /  all cores: /p'
echo "== game model: one-vs-one runs per second of the other policies (1 thread and all)"
"$model" --bench --runs "$((runs / 10))" --policy random-c,types,state,central
