#!/usr/bin/env bash
# ./alley compare -j N and ./alley compare-native -j N: the cases run N at a time and print the
# same lines, in the same order, as one at a time; an N/M progress line with an ETA goes to
# stderr, none with --quiet; -j 0 is a usage error.
# usage: compare_jobs_test.sh ALLEY_SIM ALLEY_MODEL SOURCE_DIR WORK_DIR
set -uo pipefail
sim="$1"; model="$2"; src="$3"; work="$4"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
cmp=(python3 "$src/tools/compare/alley_compare.py" --sim "$sim" --model "$model" --scenario "$src/scenarios/1v1.toml"
     --levels NOCOMM,STATE --seeds 1,2)
nat=(python3 "$src/tools/compare/native_compare.py" --sim "$sim" --scenario "$src/scenarios/1v1.toml"
     --fleets native --levels STATE --seeds 1,2)
lines() { sed 's/ (runs in .*)$//' "$1"; }   # the work directory differs between the runs

for j in 1 2; do
  "${cmp[@]}" -j $j --work "$work/cmp$j" > "$work/cmp$j.out" 2> "$work/cmp$j.err" || fail "compare -j $j: $(cat "$work/cmp$j.err")"
  "${nat[@]}" -j $j --work "$work/nat$j" > "$work/nat$j.out" 2> "$work/nat$j.err" || fail "compare-native -j $j: $(cat "$work/nat$j.err")"
done
[[ $(grep -c ': MATCH ' "$work/cmp1.out") == 4 ]] || fail "compare: 4 cases match: $(cat "$work/cmp1.out")"
grep -q '^4/4 cases match the model slot by slot' "$work/cmp1.out" || fail "compare: the last line"
diff <(lines "$work/cmp1.out") <(lines "$work/cmp2.out") || fail "compare -j 2 printed other lines than -j 1"
[[ $(grep -c ': MATCH ' "$work/nat1.out") == 2 ]] || fail "compare-native: 2 cases match: $(cat "$work/nat1.out")"
diff <(lines "$work/nat1.out") <(lines "$work/nat2.out") || fail "compare-native -j 2 printed other lines than -j 1"
# The progress (stderr is a file here: a line per tenth of the cases, and the last).
for n in 1 2 3 4; do
  grep -Eq "^alley compare: $n/4 cases, 1v1.toml (NOCOMM|STATE) seed [12] simavr, [0-9]+ s, ETA [0-9]+ s$" "$work/cmp2.err" \
    || fail "compare: no progress line $n/4: $(cat "$work/cmp2.err")"
done
grep -Eq "^alley compare: 4/4 cases, .* ETA 0 s$" "$work/cmp2.err" || fail "compare: ETA 0 at the end"
grep -Eq "^alley compare-native: 4/4 alley-sim runs, 1v1-STATE-s[12] (simavr|native), [0-9]+ s, ETA 0 s$" \
  "$work/nat2.err" || fail "compare-native: progress: $(cat "$work/nat2.err")"
"${cmp[@]}" -j 2 --quiet --levels STATE --seeds 1 --work "$work/quiet" > "$work/quiet.out" 2> "$work/quiet.err" \
  || fail "compare --quiet"
[[ ! -s "$work/quiet.err" ]] || fail "compare --quiet printed progress: $(cat "$work/quiet.err")"
"${cmp[@]}" -j 0 > /dev/null 2> "$work/j0.err"
rc=$?
[[ $rc == 2 ]] && grep -q -- "--jobs must be at least 1" "$work/j0.err" || fail "compare -j 0: exit $rc: $(cat "$work/j0.err")"
echo ok
