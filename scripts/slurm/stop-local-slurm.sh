#!/usr/bin/env bash
# Stops the one-node Slurm cluster of start-local-slurm.sh: slurmd, slurmctld, and munged if
# that script started it. Jobs still running are killed. Leaves the folder (logs, state) in place.
# Environment: AIC_SLURM_DIR as for start-local-slurm.sh.
set -euo pipefail

dir=${AIC_SLURM_DIR:-/tmp/aic-local-slurm}
PATH=$PATH:/usr/sbin

stop_pid_file() {  # name, pid file
  local pid
  [[ -f $2 ]] || return 0
  pid=$(cat "$2")
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 1 40); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.25
    done
    if kill -0 "$pid" 2>/dev/null; then kill -9 "$pid" 2>/dev/null || true; fi
    echo "stop-local-slurm: stopped $1 ($pid)"
  fi
  rm -f "$2"
}

stop_pid_file slurmd "$dir/slurmd.pid"
stop_pid_file slurmctld "$dir/slurmctld.pid"
if [[ -f $dir/munged.started-here ]]; then
  stop_pid_file munged /run/munge/munged.pid
  rm -f "$dir/munged.started-here"
fi
