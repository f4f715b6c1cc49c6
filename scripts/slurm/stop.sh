#!/bin/sh
# Stop what scripts/slurm/start.sh started (by pid file, or by the exact daemon name it started).
SCRATCH=${BENCHMR_SLURM_DIR:-/tmp/benchmr-slurm}
for daemon in slurmd slurmctld slurmdbd; do
    [ -f "$SCRATCH/$daemon.pid" ] && kill "$(cat "$SCRATCH/$daemon.pid")" 2>/dev/null
done
exit 0
