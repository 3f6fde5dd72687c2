# A one-node Slurm cluster on this machine for a test, sourced (bash): Debian's munge and
# slurm-wlm, munged, slurmctld and slurmd with their own key, socket, ports, state and logs in a
# temporary directory; /etc/slurm and /etc/munge are not read or touched. Cgroup-free
# (proctrack/linuxproc, task/none), no accounting; as root or as any user (the daemons run as
# the user who starts them).
#   start_slurm_cluster   starts the daemons, exports SLURM_CONF, waits until the node is idle;
#                         returns 1 with the reason on stderr if it cannot
#   stop_slurm_cluster    stops the daemons it started (by pid) and removes the directory
#   slurm_cluster_logs    the daemons' logs' tails on stderr (for a failure message)
slurm_cluster=""
slurm_pids=()

slurm_cluster_logs() {
  [[ -n "$slurm_cluster" ]] || return 0
  local f
  for f in "$slurm_cluster"/log/*; do echo "--- $f" >&2; tail -20 "$f" >&2; done
}

slurm_cluster_alive() {
  local p
  for p in "${slurm_pids[@]}"; do kill -0 "$p" 2> /dev/null && return 0; done
  return 1
}

stop_slurm_cluster() {
  local p i
  for p in "${slurm_pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for i in $(seq 50); do slurm_cluster_alive || break; sleep 0.1; done
  for p in "${slurm_pids[@]}"; do kill -9 "$p" 2> /dev/null || true; done
  slurm_pids=()
  [[ -z "$slurm_cluster" ]] || rm -rf "$slurm_cluster"
  slurm_cluster=""
}

# slurm.conf for this host (its CPUs and memory as slurmd -C finds them) on two free ports.
write_slurm_conf() {   # DIR
  local dir="$1" host ports user
  host=$(hostname -s)
  ports=$(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
  user=$(id -un)
  cat > "$dir/slurm.conf" <<EOF
ClusterName=alleytest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=${ports% *}
SlurmdPort=${ports#* }
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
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
}

start_slurm_cluster() {
  local tool i p state="" dir
  PATH="$PATH:/usr/sbin"   # munged, slurmctld and slurmd (not on a user's PATH on Debian)
  for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol; do
    command -v "$tool" > /dev/null || { echo "$tool not installed (Debian munge, slurm-wlm: ./alley setup)" >&2; return 1; }
  done
  # munged wants every directory on its socket's path searchable by all, its key's private.
  dir=$(mktemp -d /tmp/alley-slurm.XXXXXX)
  slurm_cluster="$dir"
  chmod 755 "$dir"
  mkdir -p "$dir/log" "$dir/state" "$dir/spool"
  mkdir -m 700 "$dir/munge"
  mungekey --create --bits 1024 --keyfile "$dir/munge/munge.key" > /dev/null
  munged --foreground --key-file="$dir/munge/munge.key" --socket="$dir/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
    --log-file="$dir/log/munged.log" > "$dir/log/munged.out" 2>&1 &
  slurm_pids+=($!)
  write_slurm_conf "$dir"
  export SLURM_CONF="$dir/slurm.conf"
  for i in $(seq 50); do [[ -S "$dir/munge.socket" ]] && break; sleep 0.1; done
  [[ -S "$dir/munge.socket" ]] || { echo "munged did not start" >&2; return 1; }
  slurmctld -D -f "$SLURM_CONF" > "$dir/log/slurmctld.out" 2>&1 &
  slurm_pids+=($!)
  slurmd -D -f "$SLURM_CONF" > "$dir/log/slurmd.out" 2>&1 &
  slurm_pids+=($!)
  for i in $(seq 150); do
    state=$(sinfo -h -N -o %t 2> /dev/null || true)
    [[ "$state" == idle ]] && return 0
    for p in "${slurm_pids[@]}"; do
      kill -0 "$p" 2> /dev/null || { echo "a daemon (pid $p) exited: see its log" >&2; return 1; }
    done
    sleep 0.2
  done
  echo "the node is not idle after 30 s (sinfo: '$state')" >&2
  return 1
}
