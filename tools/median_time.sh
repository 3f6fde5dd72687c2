#!/usr/bin/env bash
# median_time.sh N COMMAND [ARGS...]: the median wall time of N runs of COMMAND (output discarded),
# e.g. tools/median_time.sh 10 ./alley setup (the set-up every command runs first).
set -euo pipefail
n=$1; shift
for ((i = 0; i < n; i++)); do
  start=$(date +%s%N); "$@" > /dev/null 2>&1 || true; end=$(date +%s%N)
  echo $(((end - start) / 1000))
done | sort -n | awk -v cmd="$*" '{ t[NR] = $1 / 1e6 }
  END { m = NR % 2 ? t[(NR + 1) / 2] : (t[NR / 2] + t[NR / 2 + 1]) / 2
        printf "%s: median %.3f s of %d runs (min %.3f, max %.3f)\n", cmd, m, NR, t[1], t[NR] }'
