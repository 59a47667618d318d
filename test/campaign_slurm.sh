#!/usr/bin/env bash
# simulation/scripts/slurm_campaign.sh on a single-node Slurm started here on localhost from
# Debian's packages (munged, slurmctld, slurmd; proctrack/linuxproc and task/none, which run as
# root without cgroups): a 4-shard campaign of paper.yaml seeds 1-8 and its merge job give, seed
# for seed, the outcomes of the same campaign on one machine (all but the wall time); a shard
# pre-empted with `scancel --signal=TERM` keeps its completed runs, and submitting again finishes
# the campaign. Where the daemons cannot start, the test says why and fails.
set -euo pipefail
src="$1"; sim="$2"
source "$src/test/campaign_test_util.sh"
fail() { echo "FAIL: $*"; exit 1; }
for c in munged slurmctld slurmd sbatch squeue scontrol scancel; do
  command -v "$c" > /dev/null || fail "$c not found: install Debian's slurm-wlm and munge (scripts/test does)"
done
[ "$(id -u)" -eq 0 ] || fail "slurmd runs as root here: run the test as root"
tmp=$(mktemp -d)
pids=()
cleanup() {
  local p
  # The jobs first (their processes belong to slurmd's steps), then the daemons.
  if [ -n "${SLURM_CONF:-}" ] && [ ${#pids[@]} -ge 3 ]; then
    scancel --full --quiet --partition=local 2>/dev/null || true
    for _ in $(seq 1 120); do squeue -h 2>/dev/null | grep -q . || break; sleep 0.5; done
  fi
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
host=$(hostname -s)
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log"
chmod 700 "$tmp/munge"
# munge: a key and a socket of this test's own.
dd if=/dev/urandom of="$tmp/munge/key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/key"
munged --force --key-file="$tmp/munge/key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munge/pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/seed" \
  || fail "munged did not start: $(cat "$tmp/log/munged.log" 2>/dev/null)"
pids+=("$(cat "$tmp/munge/pid")")
cat > "$tmp/slurm.conf" <<CONF
ClusterName=deckland
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MinJobAge=3600
KillWait=30
SlurmdTimeout=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -i || fail "slurmctld did not start: $(tail -n 20 "$tmp/log/slurmctld.log" 2>/dev/null)"
for _ in $(seq 1 100); do [ -s "$tmp/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$tmp/slurmctld.pid")")
slurmd || fail "slurmd did not start: $(tail -n 20 "$tmp/log/slurmd.log" 2>/dev/null)"
for _ in $(seq 1 100); do [ -s "$tmp/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$tmp/slurmd.pid")")
for i in $(seq 1 300); do
  sinfo -h -o '%T' 2>/dev/null | grep -qE '^idle' && break
  [ "$i" -eq 300 ] && fail "the node never became idle: $(sinfo 2>&1; tail -n 20 "$tmp/log/slurmd.log" "$tmp/log/slurmctld.log")"
  sleep 0.2
done
echo "Slurm up on $host"

state() { scontrol show job "$1" 2>/dev/null | grep -oE 'JobState=[A-Z_]+' | head -n 1 | cut -d= -f2; }
# wait_gone JOB...: until no job given is pending or running.
wait_gone() {
  local j
  for j in "$@"; do
    while squeue -h -j "$j" 2>/dev/null | grep -q .; do sleep 0.5; done
  done
}
scen="$src/config/scenarios/paper.yaml"
opts=(-- --no-render)
export DECKLAND_SIM="$sim"
submit="$src/simulation/scripts/slurm_campaign.sh"

# One machine.
t0=$(date +%s.%N)
"$sim" --scenario "$scen" --seeds 1-8 --jobs 2 --no-render --out "$tmp/one" > /dev/null
t1=$(date +%s.%N)
# The same through Slurm: 4 shards and the merge.
line=$("$submit" "$scen" 1-8 4 "$tmp/slurm" "${opts[@]}")
echo "$line"
array=$(sed -nE 's/^array job ([0-9]+), merge job ([0-9]+)$/\1/p' <<<"$line")
merge=$(sed -nE 's/^array job ([0-9]+), merge job ([0-9]+)$/\2/p' <<<"$line")
[ -n "$array" ] && [ -n "$merge" ] || fail "slurm_campaign.sh did not print the jobs: $line"
wait_gone "$array" "$merge"
t2=$(date +%s.%N)
[ "$(state "$merge")" = COMPLETED ] || fail "merge job $(state "$merge"): $(cat "$tmp/slurm/slurm/"*.log)"
# (printed for docs/perf.md, not tested)
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "wall time: one machine (--jobs 2) %.1f s; Slurm, 4 shards of 1 CPU and the merge, from the submission to the end of the merge %.1f s\n", b - a, c - b }'
cat "$tmp/slurm/slurm/merge.log"
[ "$(field "$tmp/slurm/summary.json" runs)" -eq 8 ] || fail "the merged summary does not count 8 runs"
[ "$(wc -l < "$tmp/slurm/outcomes.jsonl")" -eq 8 ] || fail "outcomes.jsonl does not hold 8 outcomes"
grep -F "| slurm | 8 |" "$tmp/slurm/report.md" || fail "report.md has no row of the 8 runs"
# Seed for seed: outcome.json identical but for the wall time.
same_outcomes "$tmp/one" "$tmp/slurm" || fail "Slurm's campaign differs from one machine's"

# Pre-emption: shard 2 of a new campaign signalled once a run of it is in flight.
line=$("$submit" "$scen" 1-8 4 "$tmp/pre" "${opts[@]}")
array=$(sed -nE 's/^array job ([0-9]+), merge job ([0-9]+)$/\1/p' <<<"$line")
merge=$(sed -nE 's/^array job ([0-9]+), merge job ([0-9]+)$/\2/p' <<<"$line")
# Shard 2's seeds: 2 and 6 (ranks 1 and 5 of 1-8).
for i in $(seq 1 6000); do
  [ -f "$tmp/pre/seed_000002/claim" ] || [ -f "$tmp/pre/seed_000006/claim" ] && break
  [ "$i" -eq 6000 ] && fail "shard 2 never started a run"
  sleep 0.05
done
# (scancel's status is not the test's: when the shard ends within its retry, it reports an error.)
scancel --signal=TERM "${array}_2" || true
wait_gone "$array"
cat "$tmp/pre/slurm/shard_2.log"
grep -F "campaign: stopped by SIGTERM:" "$tmp/pre/slurm/shard_2.log" || fail "shard 2 was not stopped by the signal"
grep -F "the same command with --resume finishes it" "$tmp/pre/slurm/shard_2.log"
[ -z "$(find "$tmp/pre" -name 'claim*' -o -name '*.tmp')" ] || fail "claims or temporary files left by the stopped shard"
if pgrep -f -- "--out $tmp/pre" > /dev/null; then fail "a process of the stopped shard still runs"; fi
wait_gone "$merge"
[ "$(state "$merge")" != COMPLETED ] || fail "the merge ran although shard 2 did not end well"
kept=$(find "$tmp/pre" -name outcome.json | wc -l)
[ "$kept" -lt 8 ] || fail "shard 2 was not stopped early"
n2=0
for f in "$tmp/pre/seed_000002/outcome.json" "$tmp/pre/seed_000006/outcome.json"; do
  [ -f "$f" ] && n2=$((n2 + 1))
done
echo "pre-empted: $kept of 8 runs kept, $n2 of shard 2's 2"
# Submitting again finishes it.
line=$("$submit" "$scen" 1-8 4 "$tmp/pre" "${opts[@]}")
array=$(sed -nE 's/^array job ([0-9]+), merge job ([0-9]+)$/\1/p' <<<"$line")
merge=$(sed -nE 's/^array job ([0-9]+), merge job ([0-9]+)$/\2/p' <<<"$line")
wait_gone "$array" "$merge"
[ "$(state "$merge")" = COMPLETED ] || fail "the merge after the resume: $(state "$merge")"
grep -F "campaign: $((2 - n2)) run, $n2 kept from before, 0 failed" "$tmp/pre/slurm/shard_2.log" \
  || fail "shard 2 did not run exactly its seeds left: $(cat "$tmp/pre/slurm/shard_2.log")"
[ "$(field "$tmp/pre/summary.json" runs)" -eq 8 ] || fail "the resume did not finish the campaign"
same_outcomes "$tmp/one" "$tmp/pre" || fail "the resumed campaign differs from one machine's"
echo "ok"
