#!/usr/bin/env bash
# A real single-node Slurm on localhost (Debian's slurm-wlm and munge): starts
# munged, slurmctld and slurmd with a private configuration in a temporary
# folder, submits a 4-shard validation through tools/slurm/submit_validation.sh
# (job array + dependent merge), waits for it and checks that the merged
# validation.json equals the single-machine run byte for byte. Stops the
# daemons it started on exit. Needs root (slurmd runs the jobs as root here).
#   tests/slurm/slurm_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(realpath "$1")" src="$(realpath "$2")"
pathwarp="$build/bin/pathwarp"
fail() { echo "slurm_test: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "needs root (slurmd and munged are started by the test)"
for b in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$b" > /dev/null || fail "$b not found: install slurm-wlm and munge (tools/setup.sh)"
done

tmp="$(mktemp -d /tmp/pathwarp_slurm_XXXXXX)"
chmod 700 "$tmp"
pids=()
cleanup() {
  for f in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munged.pid"; do
    [ -s "$f" ] && kill "$(cat "$f")" 2> /dev/null || true
  done
  sleep 1
  for f in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munged.pid"; do
    [ -s "$f" ] && kill -9 "$(cat "$f")" 2> /dev/null || true
  done
  if [ "${PATHWARP_KEEP_SLURM_TMP:-0}" = 1 ]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
on_error() {
  echo "--- logs" >&2
  tail -n 30 "$tmp"/*.log "$tmp"/out/*.log 2> /dev/null >&2 || true
}
trap 'on_error' ERR

# free TCP ports for slurmctld and slurmd
ports=($(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1",0)) for x in s]
print(*[x.getsockname()[1] for x in s])'))
host="$(hostname -s)"

# munge: a private key and socket
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
mkdir -m 700 "$tmp/munge"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge/seed"

mkdir -p "$tmp/state" "$tmp/spool"
cpus="$(nproc)"
cat > "$tmp/slurm.conf" << CONF
ClusterName=pathwarp-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -i
slurmd
for _ in $(seq 60); do
  sinfo -h -o %t 2> /dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 1
done
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)' || fail "the node did not come up: $(sinfo 2>&1)"

# a short car manoeuvre with perturbations, planned once
cat > "$tmp/car.yaml" << 'YAML'
name: car-slurm
units: m
vehicle: {tractor: {wheelbase: 2.5, length: 4, width: 1.8}}
start: {x: 0, y: 0, heading: 0}
goal: {x: 6, y: 1, heading: 0}
obstacles:
  - [[-5, -3], [12, -3], [12, -2.5], [-5, -2.5]]
planner:
  harmonics: 3
  initial_guess: [{until: 1.0, speed: 6, steering_rate: 0}]
simulation: {max_speed: 2}
validation:
  perturbations:
    friction: {uniform: [0.6, 1.0]}
    mass_scale: {normal: [1, 0.1]}
    steering_bias: {normal: [0, 0.3]}
    actuator_delay: {uniform: [0, 0.02]}
    feedback_noise: {position: 0.001}
YAML
"$pathwarp" plan "$tmp/car.yaml" -o "$tmp/plan" > /dev/null
plan="$tmp/plan/plan.json"

# the single-machine run
"$pathwarp" validate "$plan" --samples 10 --seed 3 -j 2 --no-figures -o "$tmp/single" > /dev/null ||
  [ $? -eq 2 ] || fail "single validate failed"

# the 4-shard run on Slurm
read -r _ array _ merge < <("$src/tools/slurm/submit_validation.sh" "$plan" 10 4 "$tmp/out" 3)
echo "submitted array $array, merge $merge"
for _ in $(seq 300); do
  [ -z "$(squeue -h -j "$array,$merge" 2> /dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -j "$array,$merge" 2> /dev/null)" ] || fail "jobs still queued after 300 s"
[ -f "$tmp/out/merged/validation.json" ] || fail "no merged validation.json (merge job failed?)"
cmp "$tmp/single/validation.json" "$tmp/out/merged/validation.json" ||
  fail "the merged result differs from the single-machine run"
for i in 1 2 3 4; do
  [ -f "$tmp/out/shard-$i/validation.json" ] || fail "shard $i wrote nothing"
done
echo "slurm_test: 4 shards merged on Slurm equal the single-machine run"
