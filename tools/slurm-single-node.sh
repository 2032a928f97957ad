#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A private single-node Slurm on this machine, for the campaign tests and for trying
# `hevctl campaign slurm` without a cluster (Debian's slurm-wlm and munge; run as root):
#   tools/slurm-single-node.sh start DIR   munged --force, slurmctld and slurmd on localhost,
#                                          everything (key, sockets, state, spool, logs, pid
#                                          files, slurm.conf) under DIR, unprivileged ports;
#                                          prints `export SLURM_CONF=DIR/slurm.conf`
#   tools/slurm-single-node.sh stop DIR    stops the three daemons by their process ids
# Waits up to 30 s for the node to become idle; exit 1 (with the daemons' logs) otherwise.
# HEVCTL_SLURM_MAX_ARRAY_SIZE sets the cluster's MaxArraySize (default Slurm's 1001): a small
# one makes a campaign split its shards into several job arrays.
set -euo pipefail

usage() { sed -n '3,10p' "${BASH_SOURCE[0]}"; exit 2; }
(($# == 2)) || usage
action=$1
dir=$(mkdir -p "$2" && cd "$2" && pwd)

stop() {
  for pid_file in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munged.pid"; do
    [[ -f "$pid_file" ]] || continue
    pid=$(cat "$pid_file")
    if kill -0 "$pid" 2>/dev/null; then
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$pid_file"
  done
}

case "$action" in
  stop) stop; exit 0 ;;
  start) ;;
  *) usage ;;
esac

for program in munged mungekey slurmctld slurmd sinfo; do
  command -v "$program" >/dev/null ||
    { echo "slurm-single-node: $program not found (tools/setup-deps.sh installs slurm-wlm, munge)" >&2; exit 1; }
done
mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
chmod 700 "$dir/munge"
[[ -f "$dir/munge/munge.key" ]] || mungekey --create --keyfile="$dir/munge/munge.key" --force
chmod 600 "$dir/munge/munge.key"
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed"

# Ports from the directory's name hash, so that two private clusters do not collide.
base=$((20000 + $(printf '%s' "$dir" | cksum | cut -d' ' -f1) % 20000))
cpus=$(nproc)
cat > "$dir/slurm.conf" <<EOF
ClusterName=hevctl
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
NodeName=localhost NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
MaxArraySize=${HEVCTL_SLURM_MAX_ARRAY_SIZE:-1001}
PartitionName=hevctl Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -i -f "$SLURM_CONF"
slurmd -N localhost -f "$SLURM_CONF"
for _ in $(seq 300); do
  if sinfo -h -o '%t' 2>/dev/null | grep -qx 'idle'; then
    echo "export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.1
done
echo "slurm-single-node: the node did not become idle in 30 s; sinfo: $(sinfo 2>&1 | tr '\n' ' ')" >&2
tail -n 20 "$dir"/*.log >&2 || true
stop
exit 1
