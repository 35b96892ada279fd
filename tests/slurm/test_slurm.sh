#!/usr/bin/env bash
# A real single-node Slurm on this machine (issue 16): munged, slurmctld and slurmd on localhost,
# configured here in a temporary folder and torn down after. Submits the drape array of a small
# dataset (scripts/slurm/submit.sh: 3 shards, then merge + train), checks that the merged
# positions.npy equals a serial run's, then cancels a running shard of a second submission with
# scancel, resubmits it (--tasks) and checks the resumed dataset equals the serial run too.
# Exits 77 (CTest: skipped) when Slurm or munge is not installed or cannot start here.
# Usage: test_slurm.sh VFIT SOURCE_DIR
set -uo pipefail
VFIT=$1
SRC=$2
skip() { echo "SKIP: $*"; exit 77; }
for b in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo; do
  command -v "$b" >/dev/null || skip "$b not installed (Debian slurm-wlm and munge; scripts/deps.sh installs them)"
done
[ "$(id -u)" -eq 0 ] || skip "needs root to run slurmd"
T=$(mktemp -d /tmp/vfit-slurm.XXXXXX)
chmod 755 "$T"
export SLURM_CONF=$T/slurm.conf
cleanup() {
  scontrol shutdown >/dev/null 2>&1
  sleep 1
  for p in "$T"/slurmd.pid "$T"/slurmctld.pid "$T"/munged.pid; do [ -f "$p" ] && kill "$(cat "$p")" 2>/dev/null; done
  rm -rf "$T"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$T"/*.log; do echo "--- $f"; tail -20 "$f"; done; exit 1; }

# munge: a fresh key and socket of our own.
mkdir -p "$T/munge"
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 700 "$T/munge"; chmod 400 "$T/munge/munge.key"
munged --force --key-file="$T/munge/munge.key" --socket="$T/munge/munge.socket" --pid-file="$T/munged.pid" \
  --log-file="$T/munged.log" --seed-file="$T/munge/seed" || skip "munged cannot start"

host=$(hostname -s)
port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
cpus=$(nproc)
mem=$(( $(awk '/MemTotal/{print $2}' /proc/meminfo) / 1024 - 1024 ))  # MB, for the scripts' memory requests
mkdir -p "$T/state" "$T/spool"
cat >"$SLURM_CONF" <<CONF
ClusterName=vfittest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(port)
SlurmdPort=$(port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=vfit Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
CONF
slurmctld || skip "slurmctld cannot start"
slurmd || skip "slurmd cannot start"
for i in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -qE "^idle" && break
  sleep 1
done
sinfo -h -o %T | grep -qE "^idle" || skip "the Slurm node did not come up: $(sinfo 2>&1 | tail -2)"

wait_jobs() {  # wait until no job of ours is pending or running
  for i in $(seq 600); do
    [ -z "$(squeue -h -o %i 2>/dev/null)" ] && return 0
    sleep 1
  done
  fail "jobs still running after 600 s: $(squeue)"
}

# The small dataset: 6 bodies, dress M at 5 cm.
"$VFIT" bodies --per-class 2 --test-per-class 1 -o "$T/bodies" --no-sheet -q >/dev/null || fail "bodies"
"$VFIT" dataset --pattern "$SRC/patterns/dress.json" --size M --bodies "$T/bodies" --edge-cm 5 -o "$T/serial" -q >/dev/null ||
  fail "serial dataset"

echo "== array of 3 shards, then merge and train"
VFIT=$VFIT bash "$SRC/scripts/slurm/submit.sh" --pattern "$SRC/patterns/dress.json" --size M --bodies "$T/bodies" \
  -o "$T/array" --shards 3 --edge-cm 5 --rule "$T/rules/dress-M.rule" -- --cpus-per-task=1 || fail "submit"
wait_jobs
cmp "$T/serial/positions.npy" "$T/array/positions.npy" || fail "the array's merged positions.npy differs from the serial run's"
[ -s "$T/rules/dress-M.rule" ] || fail "the dependent job trained no rule"
echo "merged positions.npy = serial; rule trained"

echo "== a shard cancelled while running, then resubmitted"
out=$(VFIT=$VFIT bash "$SRC/scripts/slurm/submit.sh" --pattern "$SRC/patterns/dress.json" --size M --bodies "$T/bodies" \
  -o "$T/resume" --shards 2 --edge-cm 5 --no-merge -- --cpus-per-task=1) || fail "submit"
id=$(awk '/^array/{print $2}' <<<"$out")
for i in $(seq 120); do  # until task 1 has a finished drape (resumable) but is still running
  squeue -h -j "${id}_1" -o %T 2>/dev/null | grep -q RUNNING && compgen -G "$T/resume/drapes/*.npy" >/dev/null && break
  sleep 0.5
done
scancel "${id}_1" || fail "scancel"
wait_jobs
VFIT=$VFIT bash "$SRC/scripts/slurm/submit.sh" --pattern "$SRC/patterns/dress.json" --size M --bodies "$T/bodies" \
  -o "$T/resume" --shards 2 --edge-cm 5 --tasks 1 -- --cpus-per-task=1 >/dev/null || fail "resubmit"
wait_jobs
grep -h "already done" "$T"/resume/slurm/drape-*_1.log | tail -1
cmp "$T/serial/positions.npy" "$T/resume/positions.npy" || fail "the resumed dataset differs from the serial run's"
echo "resumed after scancel: positions.npy = serial"
echo "slurm: ok"
