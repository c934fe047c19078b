#!/usr/bin/env bash
# A real Slurm run of a small campaign on this machine: a single-node cluster
# (Debian's slurm-wlm: slurmctld and slurmd on localhost, munge for auth), the
# job array submitted by `spacs campaign --slurm`, then the gather job, then
# the summary compared with a local run of the same campaign.
#
#   sudo tests/campaign/slurm_local_test.sh [BUILD_DIR]      (default: build/)
#
# As root it installs slurm-wlm and munge when missing, writes
# /etc/slurm/slurm.conf for this host (only when there is none), and starts
# munged, slurmctld and slurmd. Not part of the fast tier: it changes the
# machine. Exit 0 when the Slurm summary equals the local one.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
spacs=$build/bin/spacs
campaign=$root/tests/data/campaign_small-mc.json
say() { printf 'slurm_local_test: %s\n' "$*" >&2; }
[ -x "$spacs" ] || { say "no $spacs: build first"; exit 2; }

if ! command -v sbatch >/dev/null || ! command -v slurmctld >/dev/null; then
  [ "$(id -u)" = 0 ] || { say "Slurm is not installed: run as root to install slurm-wlm"; exit 2; }
  say "installing slurm-wlm and munge"
  apt-get update >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y slurm-wlm munge >&2
fi

host=$(hostname -s)
conf=/etc/slurm/slurm.conf
if [ ! -f "$conf" ]; then
  [ "$(id -u)" = 0 ] || { say "no $conf: run as root"; exit 2; }
  cpus=$(nproc)
  mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))
  say "writing $conf for one node $host ($cpus CPUs)"
  mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
  chown slurm:slurm /var/spool/slurmctld /var/log/slurm 2>/dev/null || true
  cat > "$conf" <<CONF
ClusterName=spacs-local
SlurmctldHost=$host
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmdSpoolDir=/var/spool/slurmd
StateSaveLocation=/var/spool/slurmctld
SlurmUser=root
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
fi

if ! scontrol ping >/dev/null 2>&1; then
  [ "$(id -u)" = 0 ] || { say "slurmctld is not running: run as root to start it"; exit 2; }
  say "starting munged, slurmctld, slurmd"
  [ -f /etc/munge/munge.key ] || { mkdir -p /etc/munge; dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null; }
  chown munge:munge /etc/munge/munge.key 2>/dev/null || true
  chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge && chown munge:munge /run/munge 2>/dev/null || true
  pgrep -x munged >/dev/null || su -s /bin/sh munge -c /usr/sbin/munged 2>/dev/null || /usr/sbin/munged --force
  pgrep -x slurmctld >/dev/null || slurmctld
  pgrep -x slurmd >/dev/null || slurmd
  for _ in $(seq 30); do scontrol ping >/dev/null 2>&1 && break; sleep 1; done
  scontrol update nodename="$host" state=resume >/dev/null 2>&1 || true
fi
scontrol ping >&2 || { say "slurmctld does not answer"; exit 3; }

work=$(mktemp -d /tmp/spacs-slurm.XXXXXX)   # on this node: the "shared" file system is the local one
chmod 755 "$work"
say "campaign folder $work/slurm (Slurm) and $work/local (here)"
"$spacs" campaign "$campaign" --out "$work/slurm" --jobs 3 --slurm > "$work/submitted.json"
cat "$work/submitted.json" >&2
gather_job=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["gather_job"])' "$work/submitted.json")
for _ in $(seq 300); do
  squeue -h -j "$gather_job" 2>/dev/null | grep -q . || break
  sleep 1
done
[ -f "$work/slurm/summary.json" ] || { say "no summary after the gather job; logs:"; cat "$work"/slurm/slurm/*.log >&2 || true; exit 1; }
"$spacs" campaign "$campaign" --out "$work/local" --jobs 2 2>/dev/null
/usr/bin/python3 - "$work/slurm/summary.json" "$work/local/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for s in (a, b):
    s.pop("run_time_s")
    for w in s["worst_runs"]:
        w.pop("folder"); w.pop("rerun")
assert a == b, "the Slurm summary differs from the local one"
print("Slurm campaign: %d runs, %d passed, the same summary as locally" % (a["runs"], a["passed"]))
PY
