#!/bin/bash
# A real single-node Slurm cluster for the cluster tests (issue 14): munge,
# slurmctld and slurmd from Debian 12's packages, started and stopped by the
# tests themselves (ctest fixtures). Needs root. Configuration after
# ../shared/notes/slurm-single-node.md.
#
#   slurm_cluster.sh start   # its own configuration and state in $dir, daemons started, node up
#   slurm_cluster.sh stop    # stops them (by their pid files)
#
# The cluster is private: its configuration, state, logs and pid files live in
# $dir (clients find it through SLURM_CONF=$dir/slurm.conf), and its daemons
# listen on ports of their own, so a machine's real Slurm is never touched. A
# munged already running is used as it is (it is the host's authentication).
set -euo pipefail

dir=${CAVOPT_TEST_SLURM_DIR:-/tmp/cavopt-test-slurm}
conf=$dir/slurm.conf
stop() {
  for f in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munged.pid"; do
    if [ -f "$f" ]; then
      pid=$(cat "$f")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
      rm -f "$f"
    fi
  done
}

start() {
  if [ "$(id -u)" != 0 ]; then echo "slurm_cluster.sh: needs root" >&2; exit 1; fi
  for b in /usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd; do
    [ -x "$b" ] || { echo "slurm_cluster.sh: $b missing (scripts/install-deps.sh installs it)" >&2; exit 1; }
  done
  stop
  cpus=$(nproc)
  rm -rf "$dir"
  mkdir -p "$dir/state" "$dir/spool" /run/munge
  chown slurm:slurm "$dir" "$dir/state" "$dir/spool"
  chown munge:munge /run/munge
  [ -f /etc/munge/munge.key ] || { mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null ||
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null; }
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  cat > "$conf" <<CONF
ClusterName=cavopt-test
SlurmctldHost=localhost
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=slurm
AuthType=auth/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MailProg=/bin/true
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=2
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  if ! pgrep -x munged >/dev/null; then
    runuser -u munge -- /usr/sbin/munged
    cp /run/munge/munged.pid "$dir/munged.pid" 2>/dev/null || pgrep -x munged > "$dir/munged.pid"
  fi
  export SLURM_CONF=$conf
  /usr/sbin/slurmctld -f "$conf"
  /usr/sbin/slurmd -f "$conf" -N localhost
  for _ in $(seq 100); do
    if sinfo --noheader -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      echo "slurm_cluster.sh: cluster up ($cpus CPUs)"; return 0
    fi
    sleep 0.2
  done
  echo "slurm_cluster.sh: the node did not come up; sinfo says:" >&2
  sinfo >&2 || true
  tail -20 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 || true
  exit 1
}

case "${1:-}" in
  start) start ;;
  stop) stop; echo "slurm_cluster.sh: stopped" ;;
  *) echo "usage: slurm_cluster.sh start|stop" >&2; exit 2 ;;
esac
