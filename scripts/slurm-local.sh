#!/usr/bin/env bash
# A one-machine Slurm cluster (munged + slurmctld + slurmd on localhost) in a private folder, without
# systemd: enough to run `froth sweep --backend slurm` for real (tests/slurm, README "Running on a cluster").
#
#   scripts/slurm-local.sh up   [DIR]   start it (idempotent: an already running cluster of DIR is kept)
#   scripts/slurm-local.sh down [DIR]   stop the daemons `up` started from DIR (nothing else)
#   scripts/slurm-local.sh env  [DIR]   print the line that points Slurm's commands at it:
#                                       eval "$(scripts/slurm-local.sh env)"
#
# DIR defaults to $FROTH_SLURM_DIR or /tmp/froth-slurm-$UID. The controller listens on
# $FROTH_SLURM_PORT (default 6817) and slurmd on the next port; $FROTH_SLURM_CPUS (2) and
# $FROTH_SLURM_MAX_ARRAY_SIZE (1001) shape the node and the largest array. A fresh `up` clears the jobs a
# previous cluster of DIR left behind, so an interrupted test run cannot leak jobs into the next.
# Needs the Debian packages slurmctld, slurmd, slurm-client and munge (scripts/setup.sh installs them).
set -euo pipefail

action=${1:-}
dir=${2:-${FROTH_SLURM_DIR:-/tmp/froth-slurm-$(id -u)}}
port=${FROTH_SLURM_PORT:-6817}
cpus=${FROTH_SLURM_CPUS:-2}
max_array_size=${FROTH_SLURM_MAX_ARRAY_SIZE:-1001}
conf=$dir/etc/slurm.conf

die() { echo "slurm-local: $*" >&2; exit 1; }

find_binary() {  # Debian names the daemons slurmctld-wlm / slurmd-wlm; slurmctld is a link some releases add
  local name
  for name in "$@"; do
    if command -v "$name" >/dev/null 2>&1; then command -v "$name"; return 0; fi
    if [ -x "/usr/sbin/$name" ]; then echo "/usr/sbin/$name"; return 0; fi
  done
  return 1
}

# A pid file of DIR names a live process whose command line mentions DIR: only that one is ours.
our_pid() {
  local file=$dir/run/$1.pid pid
  [ -s "$file" ] || return 1
  pid=$(cat "$file")
  [ -r "/proc/$pid/cmdline" ] || return 1
  tr '\0' ' ' <"/proc/$pid/cmdline" | grep -qF -- "$dir/" || return 1
  echo "$pid"
}

stop_daemon() {
  local name=$1 pid tries
  pid=$(our_pid "$name") || { rm -f "$dir/run/$name.pid"; return 0; }
  kill -TERM "$pid" 2>/dev/null || true
  for tries in $(seq 50); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null || true
  rm -f "$dir/run/$name.pid"
}

slurm_env() { SLURM_CONF=$conf "$@"; }

cluster_answers() { slurm_env scontrol ping 2>/dev/null | grep -q "is UP"; }

node_ready() {
  local state
  state=$(slurm_env sinfo -h -N -o '%T' 2>/dev/null | head -1)
  case "$state" in idle*|mixed*|allocated*) return 0 ;; *) return 1 ;; esac
}

write_conf() {
  cat >"$conf.tmp" <<EOF
# Written by scripts/slurm-local.sh: a controller and one compute node on localhost.
ClusterName=froth
SlurmctldHost=localhost
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/run/munge.socket.2
CredType=cred/munge
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# Finished jobs stay visible to scontrol for 5 minutes (froth reads why a task ended from there).
MinJobAge=300
# Time limits are enforced within a few seconds, and killed tasks get 5 s to checkpoint.
KillWait=5
OverTimeLimit=0
InactiveLimit=0
SchedulerParameters=sched_interval=2
MaxArraySize=$max_array_size
NodeName=localhost CPUs=$cpus RealMemory=2000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$conf.tmp" "$conf"
}

show_logs() {
  local log
  for log in "$dir"/log/*.log; do
    [ -f "$log" ] || continue
    echo "---- $log" >&2
    tail -n 15 "$log" >&2
  done
}

up() {
  local munged slurmctld slurmd tries
  if our_pid munged >/dev/null && our_pid slurmctld >/dev/null && our_pid slurmd >/dev/null && cluster_answers; then
    echo "slurm-local: already up in $dir (SLURM_CONF=$conf)"
    return 0
  fi
  munged=$(find_binary munged) || die "munged not found: install the Debian package munge (scripts/setup.sh)"
  slurmctld=$(find_binary slurmctld slurmctld-wlm) || die "slurmctld not found: install the Debian package slurmctld"
  slurmd=$(find_binary slurmd slurmd-wlm) || die "slurmd not found: install the Debian package slurmd"
  command -v sbatch >/dev/null || die "sbatch not found: install the Debian package slurm-client"
  down_quietly
  rm -rf "$dir/spool"  # a fresh cluster: no jobs recovered from an earlier one
  mkdir -p "$dir/etc" "$dir/run" "$dir/log" "$dir/spool/ctld" "$dir/spool/d" "$dir/munge"
  chmod 700 "$dir/munge" "$dir/etc"
  if [ ! -s "$dir/etc/munge.key" ]; then
    dd if=/dev/urandom of="$dir/etc/munge.key" bs=1024 count=1 status=none
    chmod 600 "$dir/etc/munge.key"
  fi
  write_conf
  "$munged" --force --socket="$dir/run/munge.socket.2" --key-file="$dir/etc/munge.key" \
    --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" \
    || { show_logs; die "munged did not start"; }
  "$slurmctld" -f "$conf" || { show_logs; die "slurmctld did not start"; }
  "$slurmd" -f "$conf" -N localhost || { show_logs; die "slurmd did not start"; }
  for tries in $(seq 150); do
    if cluster_answers && node_ready; then
      echo "slurm-local: up in $dir (SLURM_CONF=$conf)"
      return 0
    fi
    sleep 0.2
  done
  show_logs
  slurm_env sinfo -N -l >&2 || true
  die "the cluster in $dir did not become ready within 30 s"
}

down_quietly() {
  # Jobs of this private cluster first, so no slurmstepd or worker outlives its slurmd.
  if our_pid slurmctld >/dev/null && cluster_answers; then
    slurm_env scancel --user="$(id -un)" 2>/dev/null || true
    for _ in $(seq 50); do
      [ -z "$(slurm_env squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  stop_daemon slurmd
  stop_daemon slurmctld
  stop_daemon munged
}

case "$action" in
  up) up ;;
  down) down_quietly; echo "slurm-local: down ($dir)" ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: $0 up|down|env [DIR]" >&2; exit 2 ;;
esac
