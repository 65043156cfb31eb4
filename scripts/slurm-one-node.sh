#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, localhost only, for trying and
# testing `granlift sweep --prepare` (docs/cluster.md). Needs root and
# Debian's slurm-wlm and munge.
#
#   bash scripts/slurm-one-node.sh start DIR [OWNER_PID]
#       starts munged, slurmctld and slurmd with every file (config, key,
#       sockets, state, logs, pid files) under DIR, and waits until the node
#       is idle; prints the line to `export SLURM_CONF=DIR/slurm.conf` for
#       sbatch, squeue and scancel. With OWNER_PID, a watchdog stops the
#       daemons when that process ends, however it ends.
#   bash scripts/slurm-one-node.sh stop DIR
#       stops them (by the PIDs in their pid files) and the watchdog.
#
# Its own munge key and socket and free TCP ports keep it apart from any
# other munge or Slurm on the machine. Settings for a sandbox without
# cgroups: proctrack/linuxproc, task/none, no accounting.
set -euo pipefail

die() { echo "slurm-one-node.sh: $*" >&2; exit 1; }

# Something accepts connections on 127.0.0.1:PORT.
listening() { (: </dev/tcp/127.0.0.1/"$1") 2>/dev/null; }

# A TCP port in [lo, lo + 2000) with it and the next one free.
free_port_pair() {
  local p
  for _ in $(seq 200); do
    p=$(( $1 + RANDOM % 2000 ))
    if ! listening "$p" && ! listening $((p + 1)); then echo "$p"; return; fi
  done
  die "no free TCP port pair found from $1"
}

# Running, and not a zombie waiting for an init that reaps late
# (/proc/PID/stat: "pid (name) state ...").
alive() {
  local st
  st=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  st=${st##*) }
  [ "${st:0:1}" != Z ]
}

stop_pidfile() {  # stop_pidfile FILE NAME: SIGTERM, up to 10 s, then SIGKILL
  local f=$1 pid
  [ -s "$f" ] || return 0
  pid=$(cat "$f")
  if alive "$pid"; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 100); do alive "$pid" || break; sleep 0.1; done
    if alive "$pid"; then
      echo "slurm-one-node.sh: $2 ($pid) did not stop on SIGTERM; SIGKILL" >&2
      kill -9 "$pid" 2>/dev/null || true
    fi
  fi
  rm -f "$f"
}

stop() {
  local dir=$1
  [ -d "$dir" ] || return 0
  stop_pidfile "$dir/watchdog.pid" watchdog
  stop_pidfile "$dir/slurmd.pid" slurmd
  stop_pidfile "$dir/slurmctld.pid" slurmctld
  stop_pidfile "$dir/munge/munged.pid" munged
}

start() {
  local dir=$1 owner=${2:-}
  [ "$(id -u)" -eq 0 ] || die "needs root (slurmd runs the jobs; SlurmUser=root)"
  for b in munged slurmctld slurmd sbatch sinfo runuser; do
    command -v "$b" >/dev/null || die "'$b' not found: apt-get install slurm-wlm munge"
  done
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  [ -e "$dir/slurm.conf" ] && die "$dir already holds a slurm.conf: stop it and use a fresh DIR"
  chmod 755 "$dir"
  local host cpus mem port
  host=$(hostname -s)
  if ! getent hosts "$host" >/dev/null; then  # slurmctld and slurmd look the node up by name
    echo "slurm-one-node.sh: the host name '$host' does not resolve: adding '127.0.0.1 $host' to /etc/hosts" >&2
    echo "127.0.0.1 $host" >> /etc/hosts
  fi
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
  port=$(free_port_pair 27000)

  # munge: a private key and socket, run as the munge user.
  mkdir -p "$dir/munge"
  head -c 1024 /dev/urandom > "$dir/munge/munge.key"
  chown -R munge:munge "$dir/munge"
  chmod 711 "$dir/munge"  # munged wants its socket folder searchable by all
  chmod 400 "$dir/munge/munge.key"
  # The daemons' own output goes to files: an inherited pipe would keep
  # whoever reads this script's output (ctest) waiting until they end.
  runuser -u munge -- munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
    --seed-file="$dir/munge/munged.seed" </dev/null >"$dir/munged.out" 2>&1 \
    || die "munged did not start: $(cat "$dir/munged.out")"
  munge -n --socket="$dir/munge/munge.socket" | unmunge --socket="$dir/munge/munge.socket" >/dev/null \
    || die "munge does not work (see $dir/munge/munged.log)"

  mkdir -p "$dir/state" "$dir/spool"
  cat > "$dir/slurm.conf" <<EOF
# One-node Slurm for tests, written by scripts/slurm-one-node.sh.
ClusterName=granlift-test
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
KillWait=5
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF" </dev/null >"$dir/slurmctld.out" 2>&1 \
    || { stop "$dir"; die "slurmctld did not start: $(cat "$dir/slurmctld.out") (see $dir/slurmctld.log)"; }
  slurmd -f "$SLURM_CONF" </dev/null >"$dir/slurmd.out" 2>&1 \
    || { stop "$dir"; die "slurmd did not start: $(cat "$dir/slurmd.out") (see $dir/slurmd.log)"; }
  if [ -n "$owner" ]; then
    # Detached, so that it outlives a killed owner.
    setsid bash "$(cd "$(dirname "$0")" && pwd)/$(basename "$0")" watch "$owner" "$dir" \
      </dev/null >/dev/null 2>&1 &
    echo $! > "$dir/watchdog.pid"
  fi
  local state=""
  for _ in $(seq 300); do
    state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.2
  done
  [ "$state" = idle ] || { stop "$dir"; die "the node is '$state', not idle, after 60 s (see $dir/slurmctld.log, $dir/slurmd.log)"; }
  echo "export SLURM_CONF=$SLURM_CONF"
}

watch() {  # the watchdog: stop DIR's daemons once OWNER_PID has ended
  while alive "$1"; do sleep 2; done
  rm -f "$2/watchdog.pid"
  stop "$2"
}

case "${1:-}" in
  watch) watch "$2" "$3" ;;
  start) [ $# -ge 2 ] || die "usage: $0 start DIR [OWNER_PID]"; start "$2" "${3:-}" ;;
  stop) [ $# -eq 2 ] || die "usage: $0 stop DIR"; stop "$2" ;;
  *) die "usage: $0 start DIR [OWNER_PID] | stop DIR" ;;
esac
