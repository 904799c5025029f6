#!/usr/bin/env bash
# Starts a one-node Slurm "cluster" on this Debian 12 machine (run as root), for job-array tests.
# Idempotent: re-running leaves running daemons alone unless slurm.conf changed.
#   start_local_slurm.sh          install if needed, configure, start munged/slurmctld/slurmd
#   start_local_slurm.sh --stop   stop slurmd, slurmctld and munged
set -euo pipefail

[ "$(id -u)" -eq 0 ] || { echo "start_local_slurm.sh: run as root" >&2; exit 1; }
NODE=$(hostname -s)
CONF=/etc/slurm/slurm.conf
LOGDIR=/var/log/slurm
# Use systemd only when it really is PID 1 (containers often run something else there).
USE_SYSTEMD=0
[ "$(pidof systemd 2>/dev/null || true)" = "1" ] && USE_SYSTEMD=1

# alive PIDFILE: true when the pid file names a running process.
alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

# stop_daemons: stop slurmd, slurmctld (and munged with "all") via systemd or their pid files.
stop_daemons() {
  if [ $USE_SYSTEMD -eq 1 ]; then
    systemctl stop slurmd slurmctld
    [ "${1:-}" = all ] && systemctl stop munge
    return 0
  fi
  local f files=(/run/slurmd.pid /run/slurmctld.pid)
  [ "${1:-}" = all ] && files+=(/run/munge/munged.pid)
  for f in "${files[@]}"; do
    if alive "$f"; then kill "$(cat "$f")"; fi
  done
  for _ in $(seq 20); do  # give them up to 10 s to exit
    local up=0
    for f in "${files[@]}"; do alive "$f" && up=1; done
    [ $up -eq 0 ] && break
    sleep 0.5
  done
}

if [ "${1:-}" = --stop ]; then stop_daemons all; echo "slurm daemons stopped"; exit 0; fi

# 1. Install slurm-wlm and munge if missing (quiet no-op when present).
missing=()
for p in slurm-wlm slurm-client munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing ${missing[*]}"
  apt-get update -q >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi

# 2. Create a munge key if missing (the Debian package normally makes one), then start munged.
if [ ! -s /etc/munge/munge.key ]; then
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
fi
if [ $USE_SYSTEMD -eq 1 ]; then
  systemctl start munge
elif ! alive /run/munge/munged.pid; then
  install -d -o munge -g munge -m 0755 /run/munge  # normally systemd's RuntimeDirectory
  runuser -u munge -- /usr/sbin/munged
fi

# 3. Write slurm.conf: one node with all CPUs and the real memory minus a 10% margin.
CPUS=$(nproc)
MEM_MB=$(free -m | awk '/^Mem:/ {print $2}')
MEM_MB=$((MEM_MB - MEM_MB / 10))
install -d -o slurm -g slurm /var/spool/slurmctld "$LOGDIR" && install -d /var/spool/slurmd
new=$(mktemp)
cat >"$new" <<EOF
# Written by benchmarks/scripts/slurm/start_local_slurm.sh: one-node local cluster.
ClusterName=local
SlurmctldHost=$NODE
SlurmUser=slurm
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=$LOGDIR/slurmctld.log
SlurmdLogFile=$LOGDIR/slurmd.log
# No cgroups (containers often lack them): Linux process tracking, no task binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# Schedule per core, so each 1-CPU array task takes one core.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
MailProg=/bin/true
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
NodeName=$NODE CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
if ! cmp -s "$new" "$CONF"; then
  stop_daemons  # the configuration changed: restart the Slurm daemons with it
  install -m 0644 "$new" "$CONF"
fi
rm -f "$new"

# 4. Start slurmctld and slurmd (as background daemons unless systemd is PID 1).
if [ $USE_SYSTEMD -eq 1 ]; then
  systemctl start slurmctld slurmd
else
  alive /run/slurmctld.pid || /usr/sbin/slurmctld
  alive /run/slurmd.pid || /usr/sbin/slurmd
fi

# 5. Wait up to 60 s for both daemons to run and the node to be usable (idle, or busy with jobs
#    from an earlier run; "idle*" means slurmd has not registered yet).
for _ in $(seq 60); do
  state=$(sinfo -h -n "$NODE" -o %T 2>/dev/null || true)
  alive /run/slurmctld.pid && alive /run/slurmd.pid || state="${state:-none} (a daemon is not running)"
  case "$state" in idle | mixed | allocated | completing) sinfo; exit 0 ;; esac
  sleep 1
done
echo "start_local_slurm.sh: node $NODE not idle after 60 s (state: '${state:-none}')" >&2
for f in "$LOGDIR/slurmctld.log" "$LOGDIR/slurmd.log" /var/log/munge/munged.log; do
  echo "--- last lines of $f" >&2
  tail -n 15 "$f" >&2 2>/dev/null || true
done
exit 1
