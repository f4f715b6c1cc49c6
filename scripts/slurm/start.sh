#!/bin/sh
# Start a single-node Slurm (Debian's slurm-wlm, munge, slurmdbd + MariaDB for accounting) on this machine, as
# root, to test benchmr's cluster path for real: sinfo shows one idle node "cpu" partition, sacct works.
#   apt-get install -y slurm-wlm munge slurmdbd mariadb-server      # once
#   scripts/slurm/start.sh                                           # idempotent; scripts/slurm/stop.sh ends it
# State, spool and logs go to $BENCHMR_SLURM_DIR (default /tmp/benchmr-slurm). No systemd, no cgroups.
set -eu
SCRATCH=${BENCHMR_SLURM_DIR:-/tmp/benchmr-slurm}
HOST=$(hostname -s)
CPUS=$(nproc)
MEMORY=$(awk '/MemTotal/ {print int($2 / 1024 * 0.85)}' /proc/meminfo)
mkdir -p "$SCRATCH/state" "$SCRATCH/spool" "$SCRATCH/log" /run/munge /run/mysqld /etc/slurm
chown munge:munge /run/munge
chown mysql:mysql /run/mysqld
chown -R slurm:slurm "$SCRATCH" 2>/dev/null || true

# munge: the package created /etc/munge/munge.key
if ! pgrep -x munged >/dev/null; then
    runuser -u munge -- /usr/sbin/munged
fi

# MariaDB and the accounting database (Debian's policy blocks starting services from the package)
if ! pgrep -x mariadbd >/dev/null; then
    runuser -u mysql -- /usr/sbin/mariadbd --socket=/run/mysqld/mysqld.sock >"$SCRATCH/log/mariadb.log" 2>&1 &
    for _ in $(seq 300); do mariadb -e "SELECT 1" >/dev/null 2>&1 && break; sleep 0.2; done  # crash recovery can take a while
fi
mariadb -e "CREATE DATABASE IF NOT EXISTS slurm_acct_db; CREATE USER IF NOT EXISTS 'slurm'@'localhost';
            GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost'; FLUSH PRIVILEGES;"

cat > /etc/slurm/slurmdbd.conf <<CONF
AuthType=auth/munge
DbdHost=localhost
SlurmUser=slurm
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=slurm
StorageLoc=slurm_acct_db
LogFile=$SCRATCH/log/slurmdbd.log
PidFile=$SCRATCH/slurmdbd.pid
CONF
chown slurm:slurm /etc/slurm/slurmdbd.conf
chmod 600 /etc/slurm/slurmdbd.conf

cat > /etc/slurm/slurm.conf <<CONF
ClusterName=benchmr
SlurmctldHost=$HOST
AuthType=auth/munge
SlurmUser=root
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=$((MEMORY / CPUS))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
ReturnToService=2
MpiDefault=none
StateSaveLocation=$SCRATCH/state
SlurmdSpoolDir=$SCRATCH/spool
SlurmctldPidFile=$SCRATCH/slurmctld.pid
SlurmdPidFile=$SCRATCH/slurmd.pid
SlurmctldLogFile=$SCRATCH/log/slurmctld.log
SlurmdLogFile=$SCRATCH/log/slurmd.log
NodeName=$HOST CPUs=$CPUS RealMemory=$MEMORY State=UNKNOWN
PartitionName=cpu Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF

if ! pgrep -x slurmdbd >/dev/null; then
    /usr/sbin/slurmdbd
    for _ in $(seq 50); do sacctmgr -n list cluster >/dev/null 2>&1 && break; sleep 0.2; done
fi
sacctmgr -i add cluster benchmr >/dev/null 2>&1 || true
pgrep -x slurmctld >/dev/null || /usr/sbin/slurmctld
pgrep -x slurmd >/dev/null || /usr/sbin/slurmd
for _ in $(seq 100); do
    sinfo -h -o %t 2>/dev/null | grep -q idle && break
    sleep 0.2
done
sinfo
