# shellcheck shell=bash
# A single-node Slurm cluster of its own, for the cluster test and the paper sweep
# (tests/cluster/): munge, slurmctld and slurmd from the Debian packages (installed when missing,
# without their Recommends), started by hand (no systemd), with their own config, ports, munge
# socket and state under a scratch directory, so that no cluster of the machine is touched.
# Needs root. Sourced:
#   start_cluster            installs, starts, waits for the node to be idle; exports SLURM_CONF
#   stop_cluster             cancels the jobs, stops the daemons by their PIDs, removes the state
#   wait_for_jobs SECONDS    until the queue is empty (the scheduler passes every ~3 s)

cluster_packages="munge slurmctld slurmd slurm-client"  # the Makefile's CLUSTER_PACKAGES (make deps-cluster)

start_cluster() {
  local missing="" p
  for p in $cluster_packages; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
  if [ -n "$missing" ]; then
    echo "installing:$missing"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing
  fi
  # Under /tmp (a unix socket's path must stay short); munged's directories reachable by the munge
  # user, its key private.
  cluster=$(mktemp -d /tmp/saltation-slurm.XXXXXX)
  chmod 0755 "$cluster"
  install -d -o munge -g munge -m 0755 "$cluster/munge"
  install -d -o munge -g munge -m 0700 "$cluster/munge/private"
  mkdir -p "$cluster/ctld" "$cluster/d"
  mungekey --create --keyfile "$cluster/munge/private/munge.key" --force
  chown munge:munge "$cluster/munge/private/munge.key"
  chmod 0400 "$cluster/munge/private/munge.key"
  runuser -u munge -- /usr/sbin/munged --socket="$cluster/munge/munge.socket" --key-file="$cluster/munge/private/munge.key" \
    --pid-file="$cluster/munge/munged.pid" --log-file="$cluster/munge/private/munged.log" \
    --seed-file="$cluster/munge/private/munge.seed"
  local host node
  host=$(hostname -s)
  # The node line as slurmd measures it (with CPUs alone it guesses the sockets wrong).
  node=$(slurmd -C | head -1)
  # SlurmUser=root: the PID file is the daemon's to remove. KillWait=5: a cancelled job's SIGKILL
  # 5 s after its SIGTERM (a run's checkpoint takes well under a second).
  cat >"$cluster/slurm.conf" <<CONF
ClusterName=saltationtest
SlurmctldHost=$host
SlurmctldPort=6917
SlurmdPort=6918
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$cluster/munge/munge.socket
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
KillWait=5
StateSaveLocation=$cluster/ctld
SlurmdSpoolDir=$cluster/d
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/slurmctld.log
SlurmdLogFile=$cluster/slurmd.log
$node State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$cluster/slurm.conf
  /usr/sbin/slurmctld
  /usr/sbin/slurmd
  local _
  for _ in $(seq 100); do sinfo -h -N -o %T 2>/dev/null | grep -qx idle && break; sleep 0.2; done
  sinfo -h -N -o %T | grep -qx idle || { echo "the node did not come up idle: $(sinfo -N 2>&1)" >&2; return 1; }
}

stop_cluster() {
  [ -n "${cluster-}" ] && [ -d "$cluster" ] || return 0
  if [ -f "$cluster/slurmctld.pid" ]; then
    scancel --user=root 2>/dev/null || true
    scontrol shutdown 2>/dev/null || true
  fi
  local f pid _
  for f in "$cluster/slurmctld.pid" "$cluster/slurmd.pid" "$cluster/munge/munged.pid"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  rm -rf "$cluster"
}

wait_for_jobs() {
  local deadline=$(($(date +%s) + $1))
  while [ -n "$(squeue -h)" ]; do
    if [ "$(date +%s)" -ge $deadline ]; then echo "jobs still queued after $1 s: $(squeue)" >&2; return 1; fi
    sleep 0.5
  done
}
