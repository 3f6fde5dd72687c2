#!/usr/bin/env bash
# ./alley bench scale as a user runs it, over a short stretch: a row per robot count (1,000
# native robots: 100 alleys, beyond the 16 radio channels), the goal lines, the growth curve's PNG.
set -euo pipefail
build=$1 tools=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
/usr/bin/python3 "$tools/scale_bench.py" "$build" --duration 1 --plot "$work/scale.png" > "$work/out.txt"
cat "$work/out.txt"
for row in "native      10     11" "native    1000   1100" "simavr     100    110"; do
  grep -q "^$row " "$work/out.txt" || { echo "FAIL: no row '$row'"; exit 1; }
done
grep -Eq "^goal: 1000 native robots >= 20x real time: (met|NOT met) \([0-9.]+x\)$" "$work/out.txt" || { echo "FAIL: native goal"; exit 1; }
grep -Eq "^goal: 100 simavr robots >= 10x real time: (met|NOT met) \([0-9.]+x\)$" "$work/out.txt" || { echo "FAIL: simavr goal"; exit 1; }
[[ "$(head -c 4 "$work/scale.png" | od -An -c | tr -d ' ')" == "211PNG" ]] || { echo "FAIL: no PNG"; exit 1; }
# Usage errors exit 2.
set +e
/usr/bin/python3 "$tools/scale_bench.py" "$build" --duration 0 > /dev/null 2>&1; rc=$?
set -e
[[ $rc == 2 ]] || { echo "FAIL: --duration 0 exited $rc, not 2"; exit 1; }
echo "PASS"
