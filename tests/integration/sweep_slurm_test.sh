#!/usr/bin/env bash
# sweep.slurm: a one-node Slurm cluster on this machine (slurm_cluster.sh: munged, slurmctld and
# slurmd in a temporary directory, stopped on any exit; /etc/slurm and /etc/munge untouched)
# runs a small sweep submitted by
# `alley sweep --slurm --submit`: the merge job's table equals a local sweep's. Then the printed
# sbatch commands, run as a user would, with one job broken: the merge job names it and fails.
# The --slurm flags' usage errors exit 2, a missing sbatch exits 1. If the daemons do not come
# up the test fails with their logs.
# usage: sweep_slurm_test.sh ALLEY_SIM SWEEP_PY SCENARIO WORK_DIR
set -euo pipefail
sim="$1"; sweep="$2"; scen="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work"
args=(--sim "$sim" --scenario "$scen" --seeds 1-4 --levels NOCOMM --native)
source "$(dirname "${BASH_SOURCE[0]}")/slurm_cluster.sh"
fail() { echo "FAIL: $*" >&2; slurm_cluster_logs; exit 1; }
trap stop_slurm_cluster EXIT
trap 'exit 1' INT TERM HUP

# The flags, no cluster needed: usage errors exit 2, a missing sbatch exits 1.
usage_error() {   # EXPECTED_MESSAGE ARGS...
  local want="$1" rc=0; shift
  python3 "$sweep" "${args[@]}" -o "$work/usage" "$@" > /dev/null 2> "$work/err.txt" || rc=$?
  [[ $rc == 2 ]] || fail "$* exit $rc, expected 2"
  grep -q -- "$want" "$work/err.txt" || fail "$*: no '$want' in: $(cat "$work/err.txt")"
}
usage_error "--submit goes with --slurm" --submit
usage_error "--slurm-chunk 0: at least 1" --slurm --slurm-chunk 0
usage_error "--time 2h: not a Slurm time limit" --slurm --time 2h
usage_error "one or the other" --slurm --emit-jobs
usage_error "has a blank or a %" --slurm -o "$work/a b"
[[ ! -e "$work/a b" ]] || fail "a refused --slurm sweep wrote its directory"
mkdir -p "$work/bin"; ln -sf "$(python3 -c "import sys; print(sys.executable)")" "$work/bin/python3"   # a PATH without sbatch
rc=0; PATH="$work/bin" python3 "$sweep" "${args[@]}" -o "$work/nosbatch" --slurm --submit > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc == 1 ]] && grep -q "sbatch not found" "$work/err.txt" || fail "no sbatch: exit $rc, $(cat "$work/err.txt")"

start_slurm_cluster || fail "no Slurm cluster"

wait_for() {   # JOB_ID...: until squeue lists none of them (2 min at most)
  local ids; ids=$(IFS=,; echo "$*")
  for i in $(seq 600); do
    [[ -z $(squeue -h -j "$ids" 2> /dev/null) ]] && return 0
    sleep 0.2
  done
  fail "jobs $ids still queued after 2 min: $(squeue -j "$ids")"
}
job_state() { scontrol show job "$1" | grep -o 'JobState=[A-Z]*' | head -1 | cut -d= -f2; }

# --submit: the array (4 jobs, 3 per task: 2 tasks) and the merge after it.
python3 "$sweep" "${args[@]}" -o "$work/slurm" --slurm --slurm-chunk 3 --time 5 --submit > "$work/submit.txt" \
  || fail "--slurm --submit: $(cat "$work/submit.txt")"
array=$(sed -n 's/^job array: \([0-9]*\)$/\1/p' "$work/submit.txt")
merge=$(sed -n 's/^merge job: \([0-9]*\) .*/\1/p' "$work/submit.txt")
[[ -n "$array" && -n "$merge" ]] || fail "no job ids in: $(cat "$work/submit.txt")"
grep -q "4 jobs as a Slurm array of 2 tasks (3 jobs per task)" "$work/submit.txt" || fail "array line: $(cat "$work/submit.txt")"
wait_for "$array" "$merge"
[[ $(job_state "$merge") == COMPLETED ]] || fail "merge job $merge: $(job_state "$merge"), $(cat "$work/slurm/slurm/merge.out")"
grep -q "4 of 4 jobs merged" "$work/slurm/slurm/merge.out" || fail "merge output: $(cat "$work/slurm/slurm/merge.out")"
grep -q "task 2 (lines 4-4 of jobs.txt): 0 failed" "$work/slurm/slurm/task-2.out" || fail "task 2's log"

# The same plan swept locally: the same tables (but the wall times).
python3 "$sweep" "${args[@]}" -j 2 -o "$work/local" --quiet > /dev/null 2>&1 || fail "local sweep"
diff <(cut -d, -f1-12 "$work/local/summary.csv") <(cut -d, -f1-12 "$work/slurm/summary.csv") \
  || fail "Slurm's summary.csv differs from the local sweep's"
diff <(cut -d, -f1-12,14 "$work/local/results.csv") <(cut -d, -f1-12,14 "$work/slurm/results.csv") \
  || fail "Slurm's results.csv differs from the local sweep's"

# --resume: only the jobs without results go into jobs.txt.
rm -rf "$work/slurm/runs/j00003"
python3 "$sweep" "${args[@]}" -o "$work/slurm" --slurm --resume > "$work/resume.txt" || fail "--slurm --resume"
[[ $(wc -l < "$work/slurm/jobs.txt") == 1 ]] && grep -q -- "--seed 3 " "$work/slurm/jobs.txt" \
  || fail "--slurm --resume: jobs.txt is not job 3 alone: $(cat "$work/slurm/jobs.txt")"

# The printed commands, as a user runs them, with job 2 broken: its task fails, the merge runs
# anyway, names the job without results and fails.
python3 "$sweep" "${args[@]}" -o "$work/broken" --slurm --slurm-chunk 2 > "$work/print.txt" || fail "--slurm"
sed -i '2s/.*/exit 7/' "$work/broken/jobs.txt"
sed -n 's/^  //p' "$work/print.txt" > "$work/submit.sh"
[[ $(wc -l < "$work/submit.sh") == 2 ]] || fail "two sbatch commands expected: $(cat "$work/print.txt")"
bash -e "$work/submit.sh" > "$work/submitted.txt" || fail "the printed commands: $(cat "$work/submitted.txt")"
merge=$(sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p' "$work/submitted.txt")
[[ -n "$merge" ]] || fail "no merge job id in: $(cat "$work/submitted.txt")"
wait_for "$merge"
[[ $(job_state "$merge") == FAILED ]] || fail "merge job $merge with a job missing: $(job_state "$merge")"
grep -q "3 of 4 jobs merged, 1 without results (j00002)" "$work/broken/slurm/merge.out" \
  || fail "the merge does not name the broken job: $(cat "$work/broken/slurm/merge.out")"
grep -q "task 1 (lines 1-2 of jobs.txt): 1 failed" "$work/broken/slurm/task-1.out" || fail "task 1's log"
echo ok
