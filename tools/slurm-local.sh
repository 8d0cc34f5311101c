#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for tests (tools/scaleout-ci.sh): munged, slurmctld
# and slurmd from Debian's packages (tools/install-deps.sh --scaleout), with every key, socket,
# state, spool, log and PID file under DIR, and stopped by those PID files. Needs root.
#   tools/slurm-local.sh start DIR   # then: export SLURM_CONF=DIR/slurm.conf
#   tools/slurm-local.sh stop DIR
# Settings (measured on Debian 12, Slurm 22.05.8): SlurmUser=root, proctrack/linuxproc,
# task/none, no accounting, no cgroup.conf. Without accounting there is no sacct: cmasim judges
# completeness from its own shard files.
set -euo pipefail
cmd=${1:?usage: tools/slurm-local.sh start|stop DIR}
dir=${2:?usage: tools/slurm-local.sh start|stop DIR}

stop_pidfile() {  # stops the daemon whose PID file this is, and waits for it to go
  local f=$1 pid
  [[ -s $f ]] || return 0
  pid=$(cat "$f")
  if kill "$pid" 2>/dev/null; then
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

if [[ $cmd == stop ]]; then
  stop_pidfile "$dir/run/slurmd.pid"
  stop_pidfile "$dir/run/slurmctld.pid"
  stop_pidfile "$dir/munge/munged.pid"
  exit 0
fi
[[ $cmd == start ]] || { echo "usage: tools/slurm-local.sh start|stop DIR" >&2; exit 2; }
[[ $(id -u) -eq 0 ]] || { echo "tools/slurm-local.sh: needs root (SlurmUser=root)" >&2; exit 2; }

mkdir -p "$dir"/{run,state,spool,log,munge}
chmod 755 "$dir"
# munged insists on a private key and directories only its user can write.
chown munge:munge "$dir/munge"
chmod 755 "$dir/munge"  # clients (slurmctld, sbatch) reach the socket; only munge writes
runuser -u munge -- dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$dir/munge/munge.key"
runuser -u munge -- /usr/sbin/munged --key-file="$dir/munge/munge.key" \
  --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"

host=$(hostname -s)
cpus=$(nproc)
cat >"$dir/slurm.conf" <<CONF
ClusterName=cmasim-ci
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/slurmd-%n
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
MaxArraySize=1001
MinJobAge=30
NodeName=localhost NodeHostname=$host CPUs=$cpus State=UNKNOWN
PartitionName=ci Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
/usr/sbin/slurmctld -f "$SLURM_CONF"
/usr/sbin/slurmd -f "$SLURM_CONF"
# Ready when the node takes jobs.
for _ in $(seq 60); do
  if sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then exit 0; fi
  sleep 0.5
done
echo "tools/slurm-local.sh: the node did not come up; logs in $dir/log/" >&2
sinfo >&2 || true
exit 1
