#!/usr/bin/env bash
# ./alley compare --matrix, CI's subset: two shapes that no other compare test has (2v2, 3v1), two
# levels, one seed, under simavr and native: every case byte-identical to the model, the table has
# a row per shape and runner and the overall line; a bad shape or --matrix with --scenario exit 2;
# with no --scenario and no --matrix the default cases run (1v1, the test-bed, 3v3).
# usage: compare_matrix_test.sh ALLEY_SIM ALLEY_MODEL SOURCE_DIR WORK_DIR
set -uo pipefail
sim="$1"; model="$2"; src="$3"; work="$4"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
cmp=(python3 "$src/tools/compare/alley_compare.py" --sim "$sim" --model "$model" --quiet)
"${cmp[@]}" --matrix --shapes 2v2,3v1 --levels NOCOMM,STATE --seeds 1 -j 2 --work "$work/m" > "$work/m.out" 2> "$work/m.err" \
  || fail "compare --matrix: exit $?: $(cat "$work/m.out" "$work/m.err")"
cat "$work/m.out"
[[ $(grep -c ': MATCH ' "$work/m.out") == 8 ]] || fail "8 cases match"
for row in "2v2    simavr" "2v2    native" "3v1    simavr" "3v1    native"; do
  grep -Eq "^$row +1/1 +1/1 +2/2 *$" "$work/m.out" || fail "no table row '$row'"
done
grep -q '^matrix: 8/8 cases byte-identical (100.0 %)$' "$work/m.out" || fail "the overall line"
[[ -s "$work/m/scenarios/3v1.toml" ]] || fail "the 3v1 scenario is not in the work directory"
"${cmp[@]}" --matrix --shapes 3x3 > /dev/null 2> "$work/bad.err"
rc=$?
[[ $rc == 2 ]] && grep -q "'3x3' is not a shape like 3v3" "$work/bad.err" || fail "bad shape: exit $rc: $(cat "$work/bad.err")"
"${cmp[@]}" --matrix --scenario "$src/scenarios/1v1.toml" > /dev/null 2> "$work/both.err"
rc=$?
[[ $rc == 2 ]] && grep -q "give no --scenario" "$work/both.err" || fail "--matrix --scenario: exit $rc"
"${cmp[@]}" --matrix --runners qemu > /dev/null 2> "$work/runner.err"
rc=$?
[[ $rc == 2 ]] && grep -q "unknown runner 'qemu'" "$work/runner.err" || fail "--runners qemu: exit $rc"
# With no --scenario (./alley compare -j 2): the three default scenarios.
"${cmp[@]}" -j 2 --levels STATE --seeds 1 --work "$work/default" > "$work/default.out" 2> "$work/default.err" \
  || fail "compare with no --scenario: exit $?: $(cat "$work/default.err")"
for scen in 1v1.toml testbed-3.toml 3v3.toml; do
  grep -Eq "^$scen +STATE +seed +1: MATCH" "$work/default.out" || fail "no default case $scen: $(cat "$work/default.out")"
done
echo ok
