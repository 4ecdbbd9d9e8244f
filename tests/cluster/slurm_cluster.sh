#!/usr/bin/env bash
# A private one-node Slurm cluster for the tests: its own munge key and socket, slurm.conf,
# free ports, spool, state and log folders, all under one folder; /etc/slurm, /etc/munge and
# any real cluster on the machine are never read or touched (SLURM_CONF points the client
# commands at the private configuration). Needs root (slurmd runs jobs as their user).
#
# As a library (the tests):
#   source slurm_cluster.sh
#   slurm_cluster_start DIR   # DIR: a new or empty folder; exports SLURM_CONF; waits for the node idle
#   ...sbatch, squeue, scancel...
#   slurm_cluster_stop        # cancels the jobs, stops slurmd, slurmctld, munged by pid
# As a command (by hand):
#   slurm_cluster.sh CMD...   # starts a cluster in a temporary folder, runs CMD, stops it
#
# Starting takes about 2 s. Set SLURM_CLUSTER_KEEP=1 to keep the folder (logs) after a stop.

# The daemons' pids, the folder and the configuration of the cluster this shell started.
slurm_cluster_dir=""
slurm_cluster_munged_pid=""
slurm_cluster_slurmctld_pid=""
slurm_cluster_slurmd_pid=""

slurm_cluster_log() { echo "slurm_cluster: $*" >&2; }

# Debian's python3 (scripts/setup.sh installs it) before whatever is first on PATH: a version
# manager's shim there can take most of a second to start.
slurm_cluster_python=python3
[[ -x /usr/bin/python3 ]] && slurm_cluster_python=/usr/bin/python3

# Fails with a message naming what is missing: the tests must not pass without a cluster.
slurm_cluster_check_tools() {
  local missing=() t
  for t in munged mungekey slurmctld slurmd sbatch squeue sinfo scancel scontrol python3; do
    command -v "$t" >/dev/null 2>&1 || missing+=("$t")
  done
  if ((${#missing[@]})); then
    slurm_cluster_log "missing commands: ${missing[*]} (scripts/setup.sh installs slurm-wlm, munge, python3)"
    return 1
  fi
  if [[ "$(id -u)" -ne 0 ]]; then
    slurm_cluster_log "must run as root (slurmd starts each job as its user); uid is $(id -u)"
    return 1
  fi
}

# Prints N TCP ports that are free on this machine now (the kernel picks them).
slurm_cluster_free_ports() {
  "$slurm_cluster_python" - "$1" <<'EOF'
import socket, sys
socks = []
for _ in range(int(sys.argv[1])):
    s = socket.socket()
    s.bind(("", 0))
    socks.append(s)
print(" ".join(str(s.getsockname()[1]) for s in socks))
EOF
}

# Prints the log files of the cluster (on a failure, to say why).
slurm_cluster_dump_logs() {
  local f
  for f in "$slurm_cluster_dir"/log/*; do
    [[ -f "$f" ]] || continue
    echo "----- $f (last 40 lines)" >&2
    tail -n 40 "$f" >&2
  done
}

# Whether the pid is a live process (a zombie counts as gone).
slurm_cluster_alive() {
  [[ -n "$1" ]] && kill -0 "$1" 2>/dev/null && [[ "$(ps -o stat= -p "$1" 2>/dev/null)" != Z* ]]
}

slurm_cluster_start() {
  local dir="$1"
  slurm_cluster_check_tools || return 1
  if [[ -z "$dir" ]] || ! mkdir -p "$dir" || [[ -n "$(ls -A "$dir")" ]]; then
    slurm_cluster_log "slurm_cluster_start needs a new or empty folder (got '$dir')"
    return 1
  fi
  dir="$(cd "$dir" && pwd)"
  slurm_cluster_dir="$dir"
  # munged refuses a socket folder that others may write to; others need execute to reach it.
  mkdir -p "$dir/munge" "$dir/etc" "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
  chmod 755 "$dir" "$dir/munge"

  mungekey --create --keyfile="$dir/munge/munge.key" || return 1
  local socket="$dir/munge/munge.socket"
  # --force: munged as root; -F: in the foreground, so that $! is its pid.
  munged -F --force --key-file="$dir/munge/munge.key" --socket="$socket" \
    --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" >>"$dir/log/munged.log" 2>&1 &
  slurm_cluster_munged_pid=$!
  local i
  for ((i = 0; i < 50; i++)); do
    [[ -S "$socket" ]] && break
    slurm_cluster_alive "$slurm_cluster_munged_pid" || break
    sleep 0.1
  done
  if ! munge -S "$socket" -n </dev/null | unmunge -S "$socket" >/dev/null 2>&1; then
    slurm_cluster_log "munged did not start on $socket"
    slurm_cluster_dump_logs
    return 1
  fi

  local host ports ctld_port d_port cpus mem_mb
  host="$(hostname -s)"
  ports="$(slurm_cluster_free_ports 2)" || return 1
  read -r ctld_port d_port <<<"$ports"
  cpus="$(nproc)"
  # Slurm wants RealMemory (MB) no larger than the node has; a little under MemTotal.
  mem_mb="$(awk '/^MemTotal:/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
  : >"$dir/etc/plugstack.conf"
  cat >"$dir/etc/slurm.conf" <<EOF
# Private one-node test cluster (tests/cluster/slurm_cluster.sh); nothing here is shared.
ClusterName=covsimtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
PlugStackConfig=$dir/etc/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
# Seconds between a job's SIGTERM (time limit, scancel) and its SIGKILL; the default is 30.
KillWait=5
# Finished jobs stay visible to squeue/scontrol this many seconds.
MinJobAge=120
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/etc/slurm.conf"
  # -D: in the foreground, so that $! is the daemon's pid; -i: no state to recover.
  slurmctld -D -i >>"$dir/log/slurmctld.out" 2>&1 &
  slurm_cluster_slurmctld_pid=$!
  slurmd -D -N "$host" >>"$dir/log/slurmd.out" 2>&1 &
  slurm_cluster_slurmd_pid=$!

  local state=""
  for ((i = 0; i < 300; i++)); do
    state="$(sinfo -h -N -n "$host" -o %T 2>/dev/null || true)"
    [[ "$state" == idle ]] && break
    if ! slurm_cluster_alive "$slurm_cluster_slurmctld_pid" ||
      ! slurm_cluster_alive "$slurm_cluster_slurmd_pid"; then
      break
    fi
    sleep 0.1
  done
  if [[ "$state" != idle ]]; then
    slurm_cluster_log "node $host not idle after start (state '${state:-none}')"
    slurm_cluster_dump_logs
    return 1
  fi
  slurm_cluster_log "node $host idle (ports $ctld_port, $d_port; $dir)"
}

# Pids of the processes this cluster's jobs run (`processes`), or of those and their
# slurmstepd (`all`): slurmstepd carries the private SLURM_CONF from slurmd, the jobs carry
# it from sbatch, plus SLURM_JOB_ID. The caller and its ancestors are never listed (a test run
# inside a Slurm job has a SLURM_JOB_ID of its own). One pass over /proc in Python: a shell
# loop forking grep for each process takes seconds.
slurm_cluster_job_pids() {
  [[ -n "${SLURM_CONF:-}" ]] || return 0
  "$slurm_cluster_python" - "$SLURM_CONF" "$1" <<'EOF'
import os, sys

conf = ("SLURM_CONF=" + sys.argv[1]).encode()
which = sys.argv[2]
mine = set()
p = os.getpid()
while p > 1:
    mine.add(p)
    try:
        with open(f"/proc/{p}/stat", "rb") as f:
            p = int(f.read().rsplit(b")", 1)[1].split()[1])
    except (OSError, ValueError, IndexError):
        break
for name in os.listdir("/proc"):
    if not name.isdigit() or int(name) in mine:
        continue
    try:
        with open(f"/proc/{name}/environ", "rb") as f:
            env = f.read().split(b"\0")
    except OSError:
        continue
    if conf not in env:
        continue
    try:
        exe = os.readlink(f"/proc/{name}/exe")
    except OSError:
        exe = ""
    # Debian's is /usr/sbin/slurmstepd-wlm.
    if (which == "all" and os.path.basename(exe).startswith("slurmstepd")) or any(
        e.startswith(b"SLURM_JOB_ID=") for e in env
    ):
        print(name)
EOF
}

# Sends TERM to the pids, waits up to $1 tenths of a second for them, then KILLs the rest.
slurm_cluster_kill_pids() {
  local tenths="$1" p i left
  shift
  (($#)) || return 0
  kill -TERM "$@" 2>/dev/null || true
  for ((i = 0; i < tenths; i++)); do
    left=0
    for p in "$@"; do slurm_cluster_alive "$p" && left=1; done
    ((left)) || break
    sleep 0.1
  done
  for p in "$@"; do
    if slurm_cluster_alive "$p"; then
      slurm_cluster_log "pid $p did not stop on TERM: KILL"
      kill -KILL "$p" 2>/dev/null || true
    fi
  done
  for p in "$@"; do wait "$p" 2>/dev/null || true; done
}

# Safe to call more than once and after a failed or partial start. Takes a second or two:
# the jobs' processes are killed by pid rather than left to Slurm's KillWait.
slurm_cluster_stop() {
  [[ -n "$slurm_cluster_dir" ]] || return 0
  local i
  if slurm_cluster_alive "$slurm_cluster_slurmctld_pid"; then
    # Cancel the pending jobs, so that none starts meanwhile, and end the running ones.
    # Bounded: a controller that is going away makes the clients retry for many seconds.
    timeout 5 scancel --quiet --user=root 2>/dev/null || true
  fi
  # shellcheck disable=SC2046
  kill -KILL $(slurm_cluster_job_pids processes) 2>/dev/null || true
  if slurm_cluster_alive "$slurm_cluster_slurmctld_pid"; then
    for ((i = 0; i < 30; i++)); do
      [[ -z "$(timeout 2 squeue -h -t running,completing,pending -o %i 2>/dev/null)" ]] && break
      sleep 0.1
    done
  fi
  slurm_cluster_kill_pids 50 $slurm_cluster_slurmd_pid $slurm_cluster_slurmctld_pid
  # Whatever is left of the jobs (slurmstepd outlives slurmd).
  # shellcheck disable=SC2046
  slurm_cluster_kill_pids 10 $(slurm_cluster_job_pids all)
  slurm_cluster_kill_pids 30 $slurm_cluster_munged_pid
  slurm_cluster_slurmd_pid="" slurm_cluster_slurmctld_pid="" slurm_cluster_munged_pid=""
  if [[ "${SLURM_CLUSTER_KEEP:-0}" == 1 ]]; then
    slurm_cluster_log "kept $slurm_cluster_dir"
  fi
  slurm_cluster_dir=""
}

# As a command: slurm_cluster.sh CMD... runs CMD with SLURM_CONF set to a fresh cluster.
if [[ "${BASH_SOURCE[0]}" == "$0" ]]; then
  set -euo pipefail
  if (($# == 0)); then
    echo "usage: slurm_cluster.sh CMD [ARGS...]   (runs CMD against a private one-node cluster)" >&2
    exit 2
  fi
  work="$(mktemp -d "${TMPDIR:-/tmp}/covsim-slurm.XXXXXX")"
  cleanup() {
    slurm_cluster_stop
    [[ "${SLURM_CLUSTER_KEEP:-0}" == 1 ]] || rm -rf "$work"
  }
  trap cleanup EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  slurm_cluster_start "$work"
  "$@"
fi
