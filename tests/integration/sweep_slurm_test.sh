#!/usr/bin/env bash
# sweep.slurm: a one-node Slurm cluster on this machine (Debian's munge and slurm-wlm: munged,
# slurmctld and slurmd, their key, sockets, state and logs in a temporary directory, stopped on
# any exit; /etc/slurm and /etc/munge untouched) runs a small sweep submitted by
# `alley sweep --slurm --submit`: the merge job's table equals a local sweep's. Then the printed
# sbatch commands, run as a user would, with one job broken: the merge job names it and fails.
# The --slurm flags' usage errors exit 2, a missing sbatch exits 1. If the daemons do not come
# up the test fails with their logs.
# usage: sweep_slurm_test.sh ALLEY_SIM SWEEP_PY SCENARIO WORK_DIR
set -euo pipefail
sim="$1"; sweep="$2"; scen="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work"
args=(--sim "$sim" --scenario "$scen" --seeds 1-4 --levels NOCOMM --native)
cluster=""
pids=()
show_logs() {
  [[ -n "$cluster" ]] || return 0
  local f
  for f in "$cluster"/log/*; do echo "--- $f" >&2; tail -20 "$f" >&2; done
}
fail() { echo "FAIL: $*" >&2; show_logs; exit 1; }
alive() { local p; for p in "${pids[@]}"; do kill -0 "$p" 2> /dev/null && return 0; done; return 1; }
stop_cluster() {   # the daemons this test started (by pid), then their directory
  local p i
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for i in $(seq 50); do alive || break; sleep 0.1; done
  for p in "${pids[@]}"; do kill -9 "$p" 2> /dev/null || true; done
  [[ -z "$cluster" ]] || rm -rf "$cluster"
}
trap stop_cluster EXIT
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
mkdir -p "$work/bin"; ln -sf "$(python3 -c "import sys; print(sys.executable)")" "$work/bin/python3"   # a PATH without sbatch
rc=0; PATH="$work/bin" python3 "$sweep" "${args[@]}" -o "$work/nosbatch" --slurm --submit > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc == 1 ]] && grep -q "sbatch not found" "$work/err.txt" || fail "no sbatch: exit $rc, $(cat "$work/err.txt")"

PATH="$PATH:/usr/sbin"   # munged, slurmctld and slurmd (not on a user's PATH on Debian)
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" > /dev/null || fail "$tool not installed (Debian munge, slurm-wlm: ./alley setup)"
done
# munged wants every directory on its socket's path searchable by all, its key dir private.
cluster=$(mktemp -d /tmp/alley-slurm.XXXXXX)
chmod 755 "$cluster"
mkdir -p "$cluster/log" "$cluster/state" "$cluster/spool"
mkdir -m 700 "$cluster/munge"
mungekey --create --bits 1024 --keyfile "$cluster/munge/munge.key" > /dev/null
munged --foreground --key-file="$cluster/munge/munge.key" --socket="$cluster/munge.socket" \
  --pid-file="$cluster/munge/munged.pid" --seed-file="$cluster/munge/munged.seed" \
  --log-file="$cluster/log/munged.log" > "$cluster/log/munged.out" 2>&1 &
pids+=($!)

host=$(hostname -s)
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
user=$(id -un)
export SLURM_CONF="$cluster/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=alleytest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$cluster/munge.socket
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/log/slurmctld.log
SlurmdLogFile=$cluster/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 $(slurmd -C | head -1 | cut -d' ' -f2-)
PartitionName=alley Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
for i in $(seq 50); do [[ -S "$cluster/munge.socket" ]] && break; sleep 0.1; done
[[ -S "$cluster/munge.socket" ]] || fail "munged did not start"
slurmctld -D -f "$SLURM_CONF" > "$cluster/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$cluster/log/slurmd.out" 2>&1 &
pids+=($!)
state=""
for i in $(seq 150); do
  state=$(sinfo -h -N -o %t 2> /dev/null || true)
  [[ "$state" == idle ]] && break
  sleep 0.2
done
[[ "$state" == idle ]] || fail "the node is not idle after 30 s (sinfo: '$state')"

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
grep -q "task 2 (lines 4-6 of jobs.txt): 0 failed" "$work/slurm/slurm/task-2.out" || fail "task 2's log"

# The same plan swept locally: the same tables (but the wall times).
python3 "$sweep" "${args[@]}" -j 2 -o "$work/local" --quiet > /dev/null 2>&1 || fail "local sweep"
diff <(cut -d, -f1-12 "$work/local/summary.csv") <(cut -d, -f1-12 "$work/slurm/summary.csv") \
  || fail "Slurm's summary.csv differs from the local sweep's"
diff <(cut -d, -f1-12,14 "$work/local/results.csv") <(cut -d, -f1-12,14 "$work/slurm/results.csv") \
  || fail "Slurm's results.csv differs from the local sweep's"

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
