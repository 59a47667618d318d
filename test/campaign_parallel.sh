#!/usr/bin/env bash
# A campaign spread with GNU parallel on localhost as docs/simulation.md shows it: 4 shards of
# paper.yaml seeds 1-8 and the summary give, seed for seed, the outcomes of the same campaign run
# at once (all but the wall time); parallel stopped by SIGTERM while shards run leaves no process
# and no half-written run, and the same command again finishes the campaign.
set -euo pipefail
src="$1"; sim="$2"
source "$src/test/campaign_test_util.sh"
fail() { echo "FAIL: $*"; exit 1; }
command -v parallel > /dev/null || fail "parallel not found: install Debian's parallel (scripts/test does)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scen="$src/config/scenarios/paper.yaml"
# The 4 shards through parallel, 2 at a time, into OUT; on SIGTERM parallel sends its jobs one
# SIGTERM and gives them 20 s (the campaigns' grace is 10 s) before SIGKILL; the jobs write
# straight to its output (--ungroup), so that the lines of jobs it stopped are not lost.
shards=(parallel --will-cite --ungroup --jobs 2 --termseq TERM,20000,KILL,25 "$sim" --scenario "$scen"
        --seeds 1-8 --no-render --shard {}/4 --resume)
merge() {
  "$sim" --scenario "$scen" --seeds 1-8 --no-render --resume --collect --out "$1"
}

"$sim" --scenario "$scen" --seeds 1-8 --jobs 2 --no-render --out "$tmp/one" > /dev/null
"${shards[@]}" --out "$tmp/par" ::: 1 2 3 4 > "$tmp/par.log"
cat "$tmp/par.log"
[ "$(grep -c '^campaign: 2 run, 0 kept from before, 0 failed' "$tmp/par.log")" -eq 4 ] \
  || fail "not every shard ran its 2 seeds"
merge "$tmp/par" | tee "$tmp/merge.log"
grep -F "campaign: 0 run, 8 kept from before, 0 failed" "$tmp/merge.log"
[ "$(wc -l < "$tmp/par/outcomes.jsonl")" -eq 8 ] || fail "outcomes.jsonl does not hold 8 outcomes"
same_outcomes "$tmp/one" "$tmp/par" || fail "parallel's campaign differs from one machine's"

# Interrupted: SIGTERM to parallel once shards have a run in flight.
"${shards[@]}" --out "$tmp/int" ::: 1 2 3 4 > "$tmp/int.log" 2>&1 &
p=$!
for i in $(seq 1 6000); do
  [ -n "$(find "$tmp/int" -name claim 2>/dev/null)" ] && break
  [ "$i" -eq 6000 ] && fail "no shard started a run"
  sleep 0.05
done
kill -TERM "$p"
rc=0; wait "$p" || rc=$?
cat "$tmp/int.log"; echo "parallel: exit $rc"
[ "$rc" -ne 0 ] || fail "parallel ended well although interrupted"
grep -F "campaign: stopped by SIGTERM" "$tmp/int.log" || fail "no shard says it was stopped"
if pgrep -f -- "--out $tmp/int" > /dev/null; then fail "a process of the campaign still runs"; fi
[ -z "$(find "$tmp/int" -name 'claim*' -o -name '*.tmp')" ] || fail "claims or temporary files left"
for d in "$tmp/int"/seed_*; do
  [ -e "$d" ] || continue
  [ -f "$d/outcome.json" ] || fail "$d has no outcome.json"
done
kept=$(find "$tmp/int" -name outcome.json | wc -l)
[ "$kept" -lt 8 ] || fail "the campaign was not stopped early"
echo "interrupted: $kept of 8 runs kept"
"${shards[@]}" --out "$tmp/int" ::: 1 2 3 4 > "$tmp/int2.log"
cat "$tmp/int2.log"
merge "$tmp/int" > /dev/null
[ "$(field "$tmp/int/summary.json" runs)" -eq 8 ] || fail "the second command did not finish the campaign"
same_outcomes "$tmp/one" "$tmp/int" || fail "the finished campaign differs from one machine's"
echo "ok"
