#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying linkbots' cluster mode on a laptop and for
# the real-scheduler tests (tests/slurm.rs, the `slurm` phase of .ci/run). Debian / Ubuntu.
#
#   bash scripts/slurm-local.sh start    # install slurm-wlm + munge if missing, start, wait idle
#   bash scripts/slurm-local.sh stop     # stop the daemons this script started
#   bash scripts/slurm-local.sh status   # sinfo, or "not running"
#
# start is idempotent: packages already installed are not reinstalled, a running cluster is left
# running. The configuration (no accounting database, one partition `debug` with every core of
# this machine, MaxArraySize small so that splitting a sweep into several arrays is exercised) is
# written to /etc/slurm/slurm.conf, marked as ours; an existing slurm.conf that is not ours (a
# real cluster) is never touched and start refuses. Daemon state, logs and pid files live in
# $LINKBOTS_SLURM_STATE (default /tmp/linkbots-slurm). Must run as root (or with sudo): slurmd
# runs jobs as their submitting user and needs root for that. No systemd needed.
set -euo pipefail

STATE="${LINKBOTS_SLURM_STATE:-/tmp/linkbots-slurm}"
CONF=/etc/slurm/slurm.conf
MARK="# linkbots scripts/slurm-local.sh: one-node test cluster"
# Array indices must be < MaxArraySize; small so a 10-shard sweep needs two arrays.
MAX_ARRAY="${LINKBOTS_SLURM_MAX_ARRAY:-8}"
sudo_=""
[ "$(id -u)" -ne 0 ] && sudo_="sudo"

install() {
  if ! command -v slurmctld >/dev/null 2>&1 || ! command -v slurmd >/dev/null 2>&1 \
    || ! command -v sbatch >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
    $sudo_ apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq --no-install-recommends \
      slurmctld slurmd slurm-client munge >/dev/null
  fi
}

write_conf() {
  if [ -f "$CONF" ] && ! grep -qF "$MARK" "$CONF"; then
    echo "slurm-local: $CONF exists and was not written by this script (a real cluster?); not touching it" >&2
    exit 1
  fi
  local host cpus
  host=$(hostname -s)
  cpus=$(nproc)
  $sudo_ mkdir -p /etc/slurm "$STATE"/{ctld,d,log}
  $sudo_ tee "$CONF" >/dev/null <<EOF
$MARK
ClusterName=linkbots-local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MaxArraySize=$MAX_ARRAY
# Finished jobs stay visible to scontrol for 5 min; the time limit is checked every few seconds.
MinJobAge=300
KillWait=5
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
  if munge -n >/dev/null 2>&1 </dev/null && unmunge </dev/null >/dev/null 2>&1; then
    return 0 # already running (ours or the system's)
  fi
  $sudo_ mkdir -p /run/munge /var/lib/munge /var/log/munge /etc/munge
  $sudo_ chown munge:munge /run/munge /var/lib/munge /var/log/munge
  if [ ! -s /etc/munge/munge.key ]; then
    $sudo_ dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  $sudo_ chown munge:munge /etc/munge/munge.key
  $sudo_ chmod 400 /etc/munge/munge.key
  $sudo_ runuser -u munge -- munged
  touch "$STATE/munged.ours"
}

running() { # pid file -> is that process alive?
  [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null
}

start() {
  install
  write_conf
  start_munge
  running "$STATE/slurmctld.pid" || $sudo_ slurmctld
  running "$STATE/slurmd.pid" || $sudo_ slurmd
  local t0=$SECONDS
  until sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; do
    if [ $((SECONDS - t0)) -ge 60 ]; then
      echo "slurm-local: the node is not idle after 60 s; logs in $STATE/log:" >&2
      tail -5 "$STATE"/log/*.log >&2 || true
      exit 1
    fi
    # A node left DOWN by an earlier unclean stop comes back with ReturnToService=2.
    scontrol update nodename="$(hostname -s)" state=resume >/dev/null 2>&1 || true
    sleep 1
  done
  echo "slurm-local: one-node cluster up in $((SECONDS - t0)) s ($(sinfo -h -o '%P %D node(s) %c cpus %T'), MaxArraySize=$MAX_ARRAY)"
}

stop() {
  local f
  for f in slurmd slurmctld; do
    if running "$STATE/$f.pid"; then
      $sudo_ kill "$(cat "$STATE/$f.pid")"
    fi
  done
  for f in slurmd slurmctld; do
    for _ in $(seq 50); do running "$STATE/$f.pid" || break; sleep 0.1; done
  done
  if [ -f "$STATE/munged.ours" ]; then
    $sudo_ munged --stop >/dev/null 2>&1 || true
    rm -f "$STATE/munged.ours"
  fi
  echo "slurm-local: stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) sinfo 2>/dev/null || echo "slurm-local: not running" ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
