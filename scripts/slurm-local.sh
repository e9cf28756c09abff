#!/usr/bin/env bash
# A single-node Slurm cluster in a temporary directory, for running the shipped job-array recipe
# (examples/slurm/) on a real scheduler: munged, slurmctld and slurmd, this host's CPUs, one
# partition.
#
#   scripts/slurm-local.sh start    bring the cluster up (does nothing if it already answers)
#   scripts/slurm-local.sh stop     stop every daemon by its own pid, remove the directory
#   scripts/slurm-local.sh status   exit 0 if all three daemons run and slurmctld answers
#   scripts/slurm-local.sh env      the exports a shell needs: eval "$(scripts/slurm-local.sh env)"
#   scripts/slurm-local.sh logs     print the daemons' logs
#
# Everything (config, munge key and socket, state, spool, pid files, logs) lives in $EVA_SLURM_DIR
# (default ${TMPDIR:-/tmp}/eva-slurm); nothing under /etc, /run or /var is read or written, so a
# Slurm or munge already installed on the machine is left alone. The daemons listen on
# $EVA_SLURM_PORT and the next port (default 16817, 16818: away from Slurm's own 6817, 6818).
# Needs root (slurmd starts jobs as the submitting user) and Debian's `slurm-wlm` and `munge`
# packages (22.05 on Debian 12). If any daemon fails to start, the ones already started are stopped
# by their pids, the logs are printed and the exit status is non-zero.
set -euo pipefail

dir="${EVA_SLURM_DIR:-${TMPDIR:-/tmp}/eva-slurm}"
port="${EVA_SLURM_PORT:-16817}"
conf="$dir/etc/slurm.conf"
# The client commands the script runs (scontrol, sinfo, scancel, squeue) talk to this cluster.
export SLURM_CONF="$conf"
# How long a daemon may take to come up or go down, in tenths of a second.
wait_tenths=300

say() { echo "slurm-local: $*" >&2; }

recorded() { # recorded NAME: the pid written when NAME was launched
  cat "$dir/run/$1.pid" 2>/dev/null
}

alive() { [ -n "$1" ] && kill -0 "$1" 2>/dev/null; }

pid_of() { # pid_of NAME: NAME's recorded pid, if that process runs with this cluster's files
  local pid
  pid="$(recorded "$1")" && alive "$pid" || return 1
  # A stale pid file (after a reboot) may name an unrelated process that reused the pid:
  # every daemon launched here has $dir on its command line.
  tr '\0' ' ' <"/proc/$pid/cmdline" 2>/dev/null | grep -qF -- "$dir" || return 1
  echo "$pid"
}

print_env() {
  echo "export SLURM_CONF='$conf'"
  echo "export EVA_SLURM_DIR='$dir'"
}

show_logs() {
  local f
  for f in "$dir"/log/*; do
    [ -f "$f" ] || continue
    echo "===== $f (last 40 lines) ====="
    tail -n 40 "$f"
  done
}

answers() { scontrol ping 2>/dev/null | grep -q 'is UP'; }

node_idle() { # the node has registered and can take jobs
  sinfo -h -N -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'
}

running() {
  pid_of munged >/dev/null && pid_of slurmctld >/dev/null && pid_of slurmd >/dev/null && answers
}

stop_one() { # stop_one NAME: SIGTERM to the pid in its pid file, SIGKILL if it outlives the wait
  local name="$1" pid i
  if ! pid="$(pid_of "$name")"; then
    # Just launched and not yet exec'd into the daemon (a failure right after launch).
    sleep 0.2
    pid="$(pid_of "$name")" || { rm -f "$dir/run/$name.pid"; return 0; }
  fi
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < wait_tenths; i++)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    say "$name (pid $pid) still running after SIGTERM, sending SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$dir/run/$name.pid"
  say "stopped $name (pid $pid)"
}

stop_all() {
  local i
  # Jobs still running (a failed test's) are cancelled first, so no job step outlives slurmd.
  if pid_of slurmctld >/dev/null; then
    scancel --partition=local 2>/dev/null || true
    for ((i = 0; i < wait_tenths; i++)); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  # Reverse order of start: the node daemon, then the controller, then authentication.
  stop_one slurmd
  stop_one slurmctld
  stop_one munged
}

launch() { # launch NAME COMMAND...: a daemon in the foreground, detached, pid recorded
  local name="$1"
  shift
  # setsid: a Ctrl-C or hangup meant for the calling shell does not reach the daemon; it is
  # stopped by its pid. The script is not a process-group leader, so setsid execs in place and
  # $! is the daemon's own pid.
  setsid "$@" </dev/null >>"$dir/log/$name.out" 2>&1 &
  echo "$!" >"$dir/run/$name.pid"
}

wait_for() { # wait_for NAME WHAT COMMAND...: poll COMMAND until it succeeds while NAME runs
  local name="$1" what="$2" i
  shift 2
  for ((i = 0; i < wait_tenths; i++)); do
    if "$@"; then return 0; fi
    if ! alive "$(recorded "$name")"; then
      say "$name exited before $what"
      return 1
    fi
    sleep 0.1
  done
  say "timed out after $((wait_tenths / 10)) s waiting for $what"
  return 1
}

write_config() {
  local host cpus
  host="$(hostname -s)"
  cpus="$(nproc)"
  mkdir -p "$dir"/{etc,munge,state,spool,run,log}
  # munged requires its socket's directories to be reachable by everyone and its key private.
  chmod 0755 "$dir" "$dir"/{etc,munge,state,spool,run,log}
  if [ ! -s "$dir/munge/munge.key" ]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  fi
  chmod 0600 "$dir/munge/munge.key"
  cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh: one node ($host, $cpus CPUs), one partition, no accounting.
ClusterName=eva-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
# The daemons' own pid files; the script stops them by the pids it recorded at launch (run/*.pid).
SlurmctldPidFile=$dir/run/slurmctld.daemon.pid
SlurmdPidFile=$dir/run/slurmd.daemon.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups: containers and CI machines rarely delegate them; processes are tracked by parent pid.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
MailProg=/bin/true
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
# Finished jobs stay visible to scontrol for 10 minutes (no slurmdbd, so no sacct).
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
  if running; then
    say "already running in $dir"
    print_env
    return 0
  fi
  for cmd in munged slurmctld slurmd scontrol sinfo; do
    command -v "$cmd" >/dev/null 2>&1 || {
      say "\`$cmd\` not found: install Debian's packages (apt-get install slurm-wlm munge)"
      return 1
    }
  done
  if [ "$(id -u)" != 0 ]; then
    say "must run as root (slurmd starts every job as its submitting user)"
    return 1
  fi
  # A half-started cluster from an earlier attempt is stopped first, so start is idempotent.
  stop_all 2>/dev/null
  rm -rf "$dir/state" "$dir/spool" "$dir/log"
  write_config
  # From here on a failure stops whatever has been started and prints the logs.
  trap 'say "start failed"; show_logs >&2; stop_all; exit 1' ERR

  launch munged munged --foreground --socket="$dir/munge/munge.socket" \
    --key-file="$dir/munge/munge.key" --pid-file="$dir/run/munged.daemon.pid" \
    --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
  wait_for munged "its socket" test -S "$dir/munge/munge.socket"
  # -i: no saved state to recover (the state directory was just emptied).
  launch slurmctld slurmctld -D -i -f "$conf"
  wait_for slurmctld "answering" answers
  launch slurmd slurmd -D -f "$conf" -N "$(hostname -s)"
  wait_for slurmd "the node registering" node_idle
  trap - ERR
  say "up in $dir: munged $(pid_of munged), slurmctld $(pid_of slurmctld), slurmd $(pid_of slurmd)"
  print_env
}

stop() {
  if [ ! -d "$dir" ]; then
    say "nothing to stop ($dir does not exist)"
    return 0
  fi
  stop_all
  rm -rf "$dir"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) if running; then say "running in $dir"; else say "not running ($dir)"; exit 1; fi ;;
  env) print_env ;;
  logs) show_logs ;;
  *)
    echo "usage: $0 start|stop|status|env|logs" >&2
    exit 2
    ;;
esac
