#!/usr/bin/env bash
# A private single-node Slurm on this machine, from Debian's packages (munge, slurmctld, slurmd;
# no systemd): `start DIR` writes DIR/slurm.conf (its own ports, this host as the only node,
# every core and the memory less 1 GiB), starts munged, slurmctld and slurmd on it and waits until
# the node is idle; `stop DIR` stops what start started. Clients find it with SLURM_CONF=DIR/slurm.conf.
# Exits non-zero with the reason (and the daemons' last log lines) where Slurm cannot start.
set -euo pipefail
ACTION="${1:?usage: single_node.sh start|stop DIR}"
D="$(mkdir -p "${2:?usage: single_node.sh start|stop DIR}" && cd "$2" && pwd)"
export SLURM_CONF="$D/slurm.conf"

stop() {
  [ -f "$D/slurm.conf" ] && scontrol shutdown >/dev/null 2>&1 || true
  for pid in "$D/slurmd.pid" "$D/slurmctld.pid"; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null || true
  done
  [ -S "$D/munge.socket" ] && munged --stop --socket="$D/munge.socket" >/dev/null 2>&1 || true
  for pid in "$D/slurmd.pid" "$D/slurmctld.pid" "$D/munged.pid"; do
    if [ -f "$pid" ]; then
      for _ in $(seq 50); do kill -0 "$(cat "$pid")" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$(cat "$pid")" 2>/dev/null || true
      rm -f "$pid"
    fi
  done
}

fail() {
  echo "single_node.sh: $1" >&2
  for log in "$D"/log/*.log; do [ -f "$log" ] && { echo "--- $log" >&2; tail -n 15 "$log" >&2; }; done
  stop
  exit 1
}

if [ "$ACTION" = stop ]; then stop; exit 0; fi
[ "$ACTION" = start ] || { echo "single_node.sh: start or stop, not '$ACTION'" >&2; exit 2; }
for tool in munged mungekey slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$tool" >/dev/null || fail "$tool not found: install Debian's slurm-wlm and munge"
done
[ "$(id -u)" -eq 0 ] || fail "needs root (slurmd runs jobs as their users)"
stop
rm -rf "$D/state" "$D/spool" "$D/log"
mkdir -p "$D/state" "$D/spool" "$D/log"
[ -f "$D/munge.key" ] || mungekey --create --keyfile="$D/munge.key" || fail "mungekey failed"
munged --force --key-file="$D/munge.key" --socket="$D/munge.socket" --log-file="$D/log/munged.log" \
  --pid-file="$D/munged.pid" --seed-file="$D/munge.seed" || fail "munged did not start"

HOST="$(hostname -s)"
PORT=$(( 20000 + ($$ % 20000) ))
MEM=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
cat > "$D/slurm.conf" <<CONF
ClusterName=scooter
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$D/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/linux
MpiDefault=none
ReturnToService=2
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$MEM State=UNKNOWN
PartitionName=scooter Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$D/slurm.conf" || fail "slurmctld did not start"
slurmd -f "$D/slurm.conf" || fail "slurmd did not start"
for _ in $(seq 100); do
  if sinfo -h -o %T 2>/dev/null | grep -qx idle; then exit 0; fi
  sleep 0.2
done
fail "the node did not come up idle within 20 s ($(sinfo -h -o %T 2>&1 || true))"
