#!/usr/bin/env bash
# ./alley sweep's [sweep] table (docs/sweep.md): in the scenario or in --sweep FILE it plans the
# same jobs as the equivalent flags; flags replace its keys and extend its grid; alley-sim runs
# (and --check accepts) a scenario that carries one; bad entries and bad --set values exit 2
# naming the file and the key.
# usage: sweep_table_test.sh ALLEY_SIM SWEEP_PY SCENARIO WORK_DIR
set -uo pipefail
sim="$1"; sweep="$2"; scen="$3"; work="$4"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
grid='seeds = "1-3"
levels = ["NOCOMM", "STATE"]
"game.k" = [2, 10]'
{ cat "$scen"; printf '\n[sweep]\n%s\n' "$grid"; } > "$work/table.toml"
printf '# the grid alone\n[sweep]\n%s\n' "$grid" > "$work/grid.toml"
plan() {   # plan DIR ARGS...: the plan's job, level, seed, run and params columns
  local dir="$1"; shift
  python3 "$sweep" --sim "$sim" --native --emit-jobs -o "$work/$dir" "$@" > /dev/null 2> "$work/$dir.err" \
    || fail "planning $dir: $(cat "$work/$dir.err")"
  cut -d, -f1-5 "$work/$dir/jobs.csv" > "$work/$dir.plan"
}
plan flags --scenario "$scen" --seeds 1-3 --levels NOCOMM,STATE --set game.k=2,10
plan table --scenario "$work/table.toml"
plan file --scenario "$scen" --sweep "$work/grid.toml"
[[ $(($(wc -l < "$work/flags.plan") - 1)) == 12 ]] || fail "12 jobs from the flags (3 seeds x 2 levels x 2 k)"
diff "$work/flags.plan" "$work/table.plan" || fail "the scenario's [sweep] table plans other jobs than the flags"
diff "$work/flags.plan" "$work/file.plan" || fail "--sweep FILE plans other jobs than the flags"
grep -q '^j00012,STATE,3,0,game.k=10$' "$work/table.plan" || fail "last job of the table: k=10, STATE, seed 3"
# Flags replace the table's keys (--seeds, --set of a key it has) and extend its grid (another key).
plan seeds --scenario "$work/table.toml" --seeds 1
[[ $(($(wc -l < "$work/seeds.plan") - 1)) == 4 ]] || fail "--seeds 1 replaces the table's seeds: 4 jobs"
plan k --scenario "$work/table.toml" --set game.k=5
[[ $(grep -c ',game.k=5$' "$work/k.plan") == 6 ]] || fail "--set game.k=5 replaces the table's k list: 6 jobs"
plan more --scenario "$work/table.toml" --set game.D=1,2
[[ $(($(wc -l < "$work/more.plan") - 1)) == 24 ]] || fail "--set game.D=1,2 extends the grid: 24 jobs"
grep -q ',game.k=2 game.D=1$' "$work/more.plan" || fail "the table's keys come first in params"
# alley-sim reads a scenario with a [sweep] table (one run ignores it) and the sweep runs it.
"$sim" --scenario "$work/table.toml" --check > "$work/check.txt" 2>&1 || fail "alley-sim --check: $(cat "$work/check.txt")"
[[ ! -s "$work/check.txt" ]] || fail "alley-sim --check printed something: $(cat "$work/check.txt")"
python3 "$sweep" --sim "$sim" --scenario "$work/table.toml" --seeds 1 --levels STATE --native -j 2 -o "$work/run" \
  > "$work/run.txt" 2> "$work/run.err" || fail "the table's sweep: $(tail -3 "$work/run.err")"
grep -q "2 of 2 jobs merged" "$work/run.txt" || fail "2 jobs run and merged"
grep -q "^alley sweep: 2/2 jobs, 0 failed, 0 not finished, [0-9]* s, ETA 0 s" "$work/run.err" || fail "progress line"
# Usage errors: exit 2 with the file and the key (a [sweep] entry) or alley-sim's own message.
usage() {   # usage TEXT ARGS...: alley sweep ARGS exits 2 and its message holds TEXT
  local text="$1"; shift
  python3 "$sweep" --sim "$sim" --native --emit-jobs -o "$work/bad" "$@" > /dev/null 2> "$work/bad.err"
  local rc=$?
  [[ $rc == 2 ]] || fail "exit $rc, not 2, for $*: $(cat "$work/bad.err")"
  grep -qF -- "$text" "$work/bad.err" || fail "'$text' not in the message for $*: $(cat "$work/bad.err")"
}
bad() {   # bad NAME ENTRY: a scenario NAME.toml whose [sweep] table has ENTRY
  { cat "$scen"; printf '\n[sweep]\n%s\n' "$2"; } > "$work/$1.toml"
  echo "$work/$1.toml"
}
usage "empty.toml:19: sweep.game.k: an empty list" --scenario "$(bad empty '"game.k" = []')"
usage "range.toml:19: sweep.seeds: '1-x' is not a number" --scenario "$(bad range 'seeds = "1-x"')"
usage "level.toml: sweep.levels: 'FOO' is not one of" --scenario "$(bad level 'levels = ["FOO"]')"
usage "nested.toml:19: sweep.game.k: [1]: each value must be" --scenario "$(bad nested 'game.k = [[1]]')"
usage "unknown.toml with game.kk=1: game.kk: unknown key (a --set value)" --scenario "$(bad unknown '"game.kk" = [1]')"
usage "value.toml with game.k=abc: game.k: must be a number" --scenario "$(bad value '"game.k" = ["abc"]')"
printf 'sweep = 3\n' > "$work/notable.toml"; cat "$scen" >> "$work/notable.toml"
usage "notable.toml:1: sweep: must be a table" --scenario "$work/notable.toml"
usage "no [sweep] table" --scenario "$scen" --sweep "$scen"
usage "game.kk: unknown key (a --set value)" --scenario "$scen" --set game.kk=1,2
usage "game.k: must be a number" --scenario "$scen" --set game.k=2,abc
usage "--set game.k=: an empty value" --scenario "$scen" --set game.k=
usage "--set =2: expected KEY=V1,V2" --scenario "$scen" --set =2
usage "--seeds: '5-1' is not a number or a range" --scenario "$scen" --seeds 5-1
[[ ! -e "$work/bad/jobs.csv" ]] || fail "a refused sweep wrote a plan"
echo ok
