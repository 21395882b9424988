#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine (controller and compute node on localhost),
# for trying and testing `aic-sweep slurm` without a real cluster. Installs nothing: it needs
# Debian's slurm-wlm and munge (scripts/setup.sh installs them). Run as root; no systemd needed,
# the daemons are started directly. Idempotent: a cluster it already started is reused.
#
#   scripts/slurm/start-local-slurm.sh        # prints the line to source for the clients
#   export SLURM_CONF=/tmp/aic-local-slurm/slurm.conf
#   sinfo
#
# Environment: AIC_SLURM_DIR (default /tmp/aic-local-slurm) holds slurm.conf, state, logs and
# pid files; AIC_SLURM_PORT (default 6817) is the controller port, the node uses the next one.
set -euo pipefail

dir=${AIC_SLURM_DIR:-/tmp/aic-local-slurm}
port=${AIC_SLURM_PORT:-6817}
conf=$dir/slurm.conf
export SLURM_CONF=$conf

die() { echo "start-local-slurm: $*" >&2; exit 1; }

for tool in slurmctld slurmd sinfo scontrol munged munge unmunge; do
  command -v "$tool" >/dev/null 2>&1 || [[ -x /usr/sbin/$tool ]] ||
    die "$tool not found: install slurm-wlm and munge (scripts/setup.sh does)"
done
PATH=$PATH:/usr/sbin
[[ $(id -u) == 0 ]] || die "run as root (the daemons run as SlurmUser=root)"

alive() { [[ -f $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

node_state() { sinfo -h -N -o '%T' 2>/dev/null | head -n 1; }

wait_idle() {
  local state=""
  for _ in $(seq 1 120); do
    state=$(node_state || true)
    case $state in
      idle | mixed | allocated) return 0 ;;
      down* | drain* | fail*)
        scontrol update NodeName="$node" State=RESUME >/dev/null 2>&1 || true ;;
    esac
    sleep 0.5
  done
  die "the node did not become idle within 60 s (state '${state:-none}'); see $dir/*.log"
}

node=$(hostname -s)

# munge: reuse a running munged, else start one (creating the key if missing).
mkdir -p "$dir"
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  key=/etc/munge/munge.key
  owner=root
  id munge >/dev/null 2>&1 && owner=munge
  mkdir -p /etc/munge /run/munge /var/lib/munge /var/log/munge
  if [[ ! -s $key ]]; then
    mungekey --create --keyfile="$key" || die "cannot create $key"
  fi
  chown "$owner:" /etc/munge "$key" /run/munge /var/lib/munge /var/log/munge
  chmod 0700 /etc/munge
  chmod 0400 "$key"
  if [[ $owner == munge ]]; then
    runuser -u munge -- munged || die "munged did not start; see /var/log/munge/munged.log"
  else
    munged --force || die "munged did not start; see /var/log/munge/munged.log"
  fi
  for _ in $(seq 1 40); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
    sleep 0.25
  done
  munge -n | unmunge >/dev/null 2>&1 || die "munged does not answer"
  touch "$dir/munged.started-here"
fi

mkdir -p "$dir/state" "$dir/spool"
if alive "$dir/slurmctld.pid" && alive "$dir/slurmd.pid" && scontrol ping >/dev/null 2>&1; then
  wait_idle
  echo "start-local-slurm: already running ($conf)"
  echo "export SLURM_CONF=$conf"
  exit 0
fi

# Stale daemons of an earlier start (one of the pair died): stop them before starting afresh.
for daemon in slurmd slurmctld; do
  if alive "$dir/$daemon.pid"; then kill "$(cat "$dir/$daemon.pid")"; sleep 1; fi
  rm -f "$dir/$daemon.pid"
done

# The node's real CPUs and memory, as slurmd sees them (keeps slurmd from draining the node).
hardware=$(slurmd -C | head -n 1 | sed -e 's/^NodeName=[^ ]* //')
[[ $hardware == *CPUs=* ]] || die "slurmd -C did not report the hardware: $hardware"

cat >"$conf.tmp" <<EOF
# Single-node Slurm cluster on localhost, written by start-local-slurm.sh.
ClusterName=aic-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
MaxArraySize=1001
MinJobAge=300
KillWait=10
SlurmdTimeout=60
NodeName=$node NodeAddr=127.0.0.1 $hardware State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
mv "$conf.tmp" "$conf"

slurmctld -f "$conf" || die "slurmctld did not start; see $dir/slurmctld.log"
for _ in $(seq 1 40); do
  scontrol ping >/dev/null 2>&1 && break
  sleep 0.25
done
scontrol ping >/dev/null 2>&1 || die "slurmctld does not answer; see $dir/slurmctld.log"
slurmd -f "$conf" || die "slurmd did not start; see $dir/slurmd.log"
wait_idle
echo "start-local-slurm: node $node idle ($conf)"
echo "export SLURM_CONF=$conf"
