#!/bin/bash
# A real single-node Slurm cluster for the cluster tests (issue 14): munge,
# slurmctld and slurmd from Debian 12's packages, started and stopped by the
# tests themselves (ctest fixtures). Needs root. Configuration after
# ../shared/notes/slurm-single-node.md.
#
#   slurm_cluster.sh start   # writes /etc/slurm/slurm.conf, starts the daemons, waits for the node
#   slurm_cluster.sh stop    # stops them (by their pid files)
set -euo pipefail

conf=/etc/slurm/slurm.conf
stop() {
  for f in /run/slurmd.pid /run/slurmctld.pid /run/munge/munged.pid; do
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
  mkdir -p /etc/slurm /var/lib/slurm/slurmctld /var/lib/slurm/slurmd /var/log/slurm /run/munge
  chown slurm:slurm /var/lib/slurm/slurmctld /var/lib/slurm/slurmd /var/log/slurm
  chown munge:munge /run/munge
  [ -f /etc/munge/munge.key ] || { mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null ||
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null; }
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  cat > "$conf" <<CONF
ClusterName=cavopt-test
SlurmctldHost=localhost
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
StateSaveLocation=/var/lib/slurm/slurmctld
SlurmdSpoolDir=/var/lib/slurm/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=2
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  runuser -u munge -- /usr/sbin/munged
  /usr/sbin/slurmctld
  /usr/sbin/slurmd -N localhost
  for _ in $(seq 100); do
    if sinfo --noheader -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      echo "slurm_cluster.sh: cluster up ($cpus CPUs)"; return 0
    fi
    sleep 0.2
  done
  echo "slurm_cluster.sh: the node did not come up; sinfo says:" >&2
  sinfo >&2 || true
  tail -20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log >&2 || true
  exit 1
}

case "${1:-}" in
  start) start ;;
  stop) stop; echo "slurm_cluster.sh: stopped" ;;
  *) echo "usage: slurm_cluster.sh start|stop" >&2; exit 2 ;;
esac
