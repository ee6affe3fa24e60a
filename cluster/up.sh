#!/usr/bin/env bash
# Brings up a single-node Slurm cluster on this machine from Debian's packages
# (slurm-wlm, munge), as root, with no cgroups and no accounting. Everything
# Slurm writes (config, spool, state, logs, pid files) goes under $FPIAC_SLURM_DIR
# (default /tmp/fpiac-slurm). Prints the `export SLURM_CONF=...` line to use.
# Idempotent: a cluster already up is left as it is. cluster/down.sh stops it.
set -euo pipefail
DIR=${FPIAC_SLURM_DIR:-/tmp/fpiac-slurm}
CONF=$DIR/slurm.conf
export SLURM_CONF=$CONF

if [ "$(id -u)" != 0 ]; then
    echo "error: cluster/up.sh runs the daemons as root (SlurmUser=root); run it as root" >&2
    exit 1
fi
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    echo "installing slurm-wlm and munge with apt-get ..." >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    apt-get install -y -qq slurm-wlm munge >/dev/null
fi

if [ -f "$DIR/slurmctld.pid" ] && kill -0 "$(cat "$DIR/slurmctld.pid")" 2>/dev/null \
    && scontrol ping >/dev/null 2>&1; then
    echo "export SLURM_CONF=$CONF"
    exit 0
fi

mkdir -p "$DIR"/{spool,state,log}
NODE=$(hostname -s)
CPUS=$(nproc)
MEM=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
cat >"$CONF" <<CONF
ClusterName=fpiac
SlurmctldHost=$NODE
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmdSpoolDir=$DIR/spool
StateSaveLocation=$DIR/state
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SchedulerType=sched/backfill
KillWait=5
MinJobAge=600
NodeName=$NODE CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=main Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
CONF

# munge: its key comes with the package; the daemon runs as `munge`
mkdir -p /run/munge
chown munge:munge /run/munge
if ! pgrep -u munge -x munged >/dev/null; then
    if [ ! -f /etc/munge/munge.key ]; then
        mungekey --create 2>/dev/null || /usr/sbin/create-munge-key -f
        chown munge:munge /etc/munge/munge.key
    fi
    runuser -u munge -- /usr/sbin/munged
fi
munge -n | unmunge >/dev/null

slurmctld -f "$CONF"
slurmd -f "$CONF"
for _ in $(seq 1 60); do
    if scontrol ping 2>/dev/null | grep -q UP \
        && sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
        echo "export SLURM_CONF=$CONF"
        exit 0
    fi
    sleep 1
done
echo "error: the Slurm daemons did not come up within 60 s; logs:" >&2
tail -n 20 "$DIR"/log/*.log >&2 || true
sinfo >&2 || true
exit 1
