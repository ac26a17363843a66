#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# A single-node SLURM on 127.0.0.1 for tests and for trying sweeps on a workstation (docs/cluster.md):
# munged + slurmctld + slurmd from the Debian packages, one node "localhost" with this machine's cores,
# one partition "debug". Run as root. The configuration, spool, logs and pid files live in DIR
# (default /tmp/trisurf-slurm); the clients need SLURM_CONF=DIR/slurm.conf in their environment.
#
#   scripts/slurm-local.sh start [DIR]   install the packages if needed, write DIR/slurm.conf, start the
#                                        daemons, wait until the node is idle; prints the export line
#   scripts/slurm-local.sh stop [DIR]    stop the daemons this script started, by their pid files
#
# munged is left alone if one is already running (it is then not stopped either).
set -eu
cmd=${1:-}
D=${2:-/tmp/trisurf-slurm}
conf=$D/slurm.conf

pid_alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

stop_pidfile() { # pidfile name: TERM, wait up to 15 s (a zombie lingers until PID 1 reaps it), then KILL
    [ -s "$1" ] || return 0
    p=$(cat "$1")
    if kill -0 "$p" 2>/dev/null; then
        kill -TERM "$p" 2>/dev/null || true
        n=0
        while kill -0 "$p" 2>/dev/null && [ $n -lt 150 ]; do
            [ "$(ps -o stat= -p "$p" 2>/dev/null | cut -c1)" = Z ] && break
            sleep 0.1; n=$((n + 1))
        done
        if kill -0 "$p" 2>/dev/null && [ "$(ps -o stat= -p "$p" 2>/dev/null | cut -c1)" != Z ]; then
            echo "slurm-local: $2 (pid $p) did not stop after TERM; KILL" >&2
            kill -KILL "$p" 2>/dev/null || true
        fi
    fi
    rm -f "$1"
}

case $cmd in
start)
    [ "$(id -u)" = 0 ] || { echo "slurm-local: run as root" >&2; exit 1; }
    if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
        # apt must not start the daemons before a configuration exists (no systemd here)
        own_policy=
        if [ ! -e /usr/sbin/policy-rc.d ]; then
            printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d; chmod 755 /usr/sbin/policy-rc.d; own_policy=1
        fi
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null ||
            { DEBIAN_FRONTEND=noninteractive apt-get update -qq &&
              DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null; }
        [ -z "$own_policy" ] || rm -f /usr/sbin/policy-rc.d
    fi
    mkdir -p "$D/spool/ctld" "$D/spool/d" "$D/log"
    cpus=$(nproc)
    mem=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
    cat > "$conf" <<EOF
# written by scripts/slurm-local.sh: one node, loopback only
ClusterName=local
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$D/spool/ctld
SlurmdSpoolDir=$D/spool/d
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$D/log/jobcomp.log
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmdTimeout=300
InactiveLimit=0
KillWait=10
MinJobAge=300
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF="$conf"
    if ! pid_alive /run/munge/munged.pid; then
        [ -s /etc/munge/munge.key ] || mungekey --create >/dev/null
        install -d -o munge -g munge -m 0755 /run/munge
        runuser -u munge -- /usr/sbin/munged
        cp /run/munge/munged.pid "$D/munged.pid"   # ours: stop stops it
    fi
    munge -n | unmunge >/dev/null || { echo "slurm-local: munge does not work" >&2; exit 1; }
    pid_alive "$D/slurmctld.pid" || /usr/sbin/slurmctld -f "$conf"
    pid_alive "$D/slurmd.pid" || /usr/sbin/slurmd -f "$conf" -N localhost
    n=0
    until scontrol ping >/dev/null 2>&1 && sinfo -h -o '%T' 2>/dev/null | grep -qx idle; do
        n=$((n + 1))
        if [ $n -gt 300 ]; then
            echo "slurm-local: the node did not become idle in 30 s; logs in $D/log" >&2
            sinfo >&2 || true
            exit 1
        fi
        sleep 0.1
    done
    echo "export SLURM_CONF=$conf"
    ;;
stop)
    stop_pidfile "$D/slurmd.pid" slurmd
    stop_pidfile "$D/slurmctld.pid" slurmctld
    stop_pidfile "$D/munged.pid" munged
    ;;
*)
    echo "usage: slurm-local.sh start|stop [DIR]" >&2
    exit 2
    ;;
esac
