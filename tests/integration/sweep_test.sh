#!/usr/bin/env bash
# ./alley sweep end to end on native robots: the plan, the runs, the merged tables; the same
# jobs through GNU parallel (--emit-jobs, parallel --sshlogin :, --merge) give the same tables;
# a missing job is reported by the merge.
# usage: sweep_test.sh ALLEY_SIM SWEEP_PY SCENARIO WORK_DIR
set -euo pipefail
sim="$1"; sweep="$2"; scen="$3"; work="$4"
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
args=(--sim "$sim" --scenario "$scen" --seeds 1-3 --levels NOCOMM,STATE --set game.k=2,10 --native)
python3 "$sweep" "${args[@]}" -j 2 -o "$work/local" > "$work/local.txt" 2> "$work/local.err" || fail "local sweep: $(tail -3 "$work/local.err")"
[[ $(($(wc -l < "$work/local/jobs.csv") - 1)) == 12 ]] || fail "12 jobs planned (3 seeds x 2 levels x 2 k)"
[[ $(($(wc -l < "$work/local/results.csv") - 1)) == 12 ]] || fail "12 rows in results.csv"
head -1 "$work/local/summary.csv" | grep -q '^params,level,runs,all_escaped,mean_elapsed,mean_elapsed_ci95,' || fail "summary.csv header"
[[ $(($(wc -l < "$work/local/summary.csv") - 1)) == 4 ]] || fail "4 groups (2 levels x 2 k)"
grep -q '^game.k=2,NOCOMM,3,' "$work/local/summary.csv" || fail "group k=2 NOCOMM with its 3 runs"
grep -q "12 of 12 jobs merged" "$work/local.txt" || fail "merge line"
grep -q "^throughput: " "$work/local.txt" || fail "throughput line"
# k changes the game: the runs at k=2 and k=10 carry it in their trace headers.
grep -q " k=2 " "$work/local/runs/j00001/trace.csv" || fail "--set game.k=2 not applied"
grep -q " k=10 " "$work/local/runs/j00012/trace.csv" || fail "--set game.k=10 not applied"
# The mean elapsed time of a group is the mean over its runs of the per-run mean (results.csv).
python3 - "$work/local" <<'PY' || fail "summary mean is not the mean of the runs"
import csv, sys
d = sys.argv[1]
rows = [r for r in csv.DictReader(open(f"{d}/results.csv")) if r["params"] == "game.k=10" and r["level"] == "NOCOMM"]
s = [r for r in csv.DictReader(open(f"{d}/summary.csv")) if r["params"] == "game.k=10" and r["level"] == "NOCOMM"][0]
m = sum(float(r["mean_elapsed"]) for r in rows) / len(rows)
assert len(rows) == 3 and abs(m - float(s["mean_elapsed"])) < 1e-3, (m, s["mean_elapsed"])
PY
# The same jobs as command lines, run by GNU parallel as on other machines (--sshlogin ':' is
# this one, as a login without ssh), merged: the same tables; every job exit 0 in its job log.
python3 "$sweep" "${args[@]}" -o "$work/par" --emit-jobs > "$work/jobs.txt" 2> /dev/null
[[ $(wc -l < "$work/jobs.txt") == 12 ]] || fail "12 command lines"
command -v parallel > /dev/null || fail "GNU parallel not installed (Debian parallel: ./alley setup)"
parallel --sshlogin 2/: --joblog "$work/par.log" < "$work/jobs.txt" || fail "parallel --sshlogin 2/: exit $?"
[[ $(awk 'NR > 1 && $7 == 0' "$work/par.log" | wc -l) == 12 ]] || fail "12 jobs exit 0 in parallel's job log"
python3 "$sweep" --merge "$work/par" > "$work/par.txt" || fail "merge after parallel"
grep -q "12 of 12 jobs merged" "$work/par.txt" || fail "merge after parallel: $(head -1 "$work/par.txt")"
diff <(cut -d, -f1-12 "$work/local/summary.csv") <(cut -d, -f1-12 "$work/par/summary.csv") \
  || fail "parallel's runs give other statistics than the local sweep"
diff <(cut -d, -f1-12,14 "$work/local/results.csv") <(cut -d, -f1-12,14 "$work/par/results.csv") \
  || fail "parallel's runs give other results than the local sweep"
# A job without results: the merge names it and fails.
rm -rf "$work/local/runs/j00005"
if python3 "$sweep" --merge "$work/local" > "$work/missing.txt"; then fail "merge with a missing job succeeded"; fi
grep -q "11 of 12 jobs merged, 1 without results (j00005)" "$work/missing.txt" || fail "missing job not named"
# Bad input: clear errors.
if python3 "$sweep" --sim "$sim" --scenario "$work/none.toml" -o "$work/x" 2> "$work/err.txt"; then fail "no scenario accepted"; fi
grep -q "no such scenario file" "$work/err.txt" || fail "missing scenario message"
if python3 "$sweep" --sim "$sim" --scenario "$scen" --levels FOO -o "$work/x" 2> "$work/err.txt"; then fail "bad level accepted"; fi
grep -q "'FOO' is not one of" "$work/err.txt" || fail "bad level message"
echo ok
