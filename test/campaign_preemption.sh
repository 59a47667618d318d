#!/usr/bin/env bash
# A campaign stopped by SIGTERM or SIGINT (what a scheduler sends on pre-emption or at its time
# limit): no process of it goes on, no half-written run is left, its last line and summary.json
# count the runs kept, and --resume finishes it. Two campaigns in one folder at once: each seed
# runs once, and the seeds the other one ran are counted as taken, not failed.
set -euo pipefail
src="$1"; sim="$2"
source "$src/test/campaign_test_util.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scen="$src/config/scenarios/paper.yaml"
# Rendered: a run lasts over a second, long enough to be signalled while in flight.
run=(--scenario "$scen" --pilot deckland)
fail() { echo "FAIL: $*"; exit 1; }
outcomes() { find "$1" -name outcome.json 2> /dev/null | wc -l; }

# stop_campaign OUT SIGNAL GRACE: start seeds 1-8 with 2 jobs, send SIGNAL once a run is in flight
# after the first has ended; the campaign's output in OUT.log, its exit code in OUT.rc.
stop_campaign() {
  local out="$1" sig="$2" grace="$3" pid rc=0 i
  "$sim" "${run[@]}" --seeds 1-8 --jobs 2 --grace "$grace" --out "$out" > "$out.log" 2>&1 &
  pid=$!
  # A run in flight: an outcome kept, a claim, and a worker seen (a run without rendering lasts
  # well under a second: between two runs there may be none for a moment).
  : > "$out.workers"
  for i in $(seq 1 6000); do
    [ "$(outcomes "$out")" -ge 1 ] && [ -n "$(find "$out" -name claim 2>/dev/null)" ] && \
      pgrep -P "$pid" > "$out.workers" && break
    kill -0 "$pid" 2>/dev/null || fail "the campaign ended before it was signalled"
    sleep 0.01
  done
  [ -s "$out.workers" ] || fail "no worker process while a run is in flight"
  kill "-$sig" "$pid"
  wait "$pid" || rc=$?
  echo "$rc" > "$out.rc"
  cat "$out.log"
  # No process of the campaign runs after it: neither its workers nor anything with its folder.
  while read -r w; do
    kill -0 "$w" 2>/dev/null && fail "worker $w still runs after the campaign ended"
  done < "$out.workers"
  if pgrep -f -- "--out $out" > /dev/null; then fail "a process of the campaign still runs"; fi
  # Nothing half-written: each seed folder holds a complete run, and no claim or temporary file.
  [ -z "$(find "$out" -name 'claim*' -o -name '*.tmp')" ] || fail "claims or temporary files left"
  for d in "$out"/seed_*; do
    [ -e "$d" ] || continue
    [ -f "$d/outcome.json" ] || fail "$d has no outcome.json"
    /usr/bin/python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$d/outcome.json" \
      || fail "$d/outcome.json is not JSON"
  done
  local kept runs
  kept=$(outcomes "$out")
  runs=$(field "$out/summary.json" runs)
  [ "$runs" -eq "$kept" ] || fail "summary.json counts $runs runs, $kept are kept"
  [ "$(field "$out/summary.json" missing)" -eq $((8 - kept)) ] || fail "summary.json: missing"
  [ "$(field "$out/summary.json" failed)" -eq 0 ] || fail "summary.json: failed"
  grep -F "$kept of 8 runs kept: the same command with --resume finishes it" "$out.log" \
    || fail "the last line does not say how many runs are kept"
  [ "$kept" -lt 8 ] || fail "the campaign was not stopped early"
}

resume_finishes() {
  local out="$1" kept
  kept=$(outcomes "$out")
  "$sim" "${run[@]}" --seeds 1-8 --jobs 2 --resume --out "$out" > "$out.resume.log"
  cat "$out.resume.log"
  grep -F "campaign: $((8 - kept)) run, $kept kept from before, 0 failed" "$out.resume.log" \
    || fail "the resume did not run exactly the seeds left"
  [ "$(field "$out/summary.json" runs)" -eq 8 ] || fail "the resume did not finish the campaign"
  [ "$(field "$out/summary.json" missing)" -eq 0 ] || fail "seeds missing after the resume"
}

# SIGTERM without grace: the runs in flight are discarded.
stop_campaign "$tmp/term" TERM 0
[ "$(cat "$tmp/term.rc")" -eq 143 ] || fail "exit code $(cat "$tmp/term.rc") after SIGTERM, not 143"
grep -F "campaign: stopped by SIGTERM:" "$tmp/term.log" || fail "no stop line"
grep -E ", [1-9][0-9]* discarded," "$tmp/term.log" || fail "the runs in flight were not discarded"
resume_finishes "$tmp/term"
# The resumed campaign flies what one uninterrupted campaign flies, seed for seed.
"$sim" "${run[@]}" --seeds 1-8 --jobs 2 --out "$tmp/whole" > /dev/null
/usr/bin/python3 "$src/simulation/scripts/campaigns.py" same "$tmp/whole" "$tmp/term" \
  --tolerance-m 0 | tail -n 1 | grep -F "8 runs compared, 0 different, 0 missing"

# SIGINT with a grace long enough: the runs in flight finish and are kept.
stop_campaign "$tmp/int" INT 3600
[ "$(cat "$tmp/int.rc")" -eq 130 ] || fail "exit code $(cat "$tmp/int.rc") after SIGINT, not 130"
grep -F "campaign: stopped by SIGINT:" "$tmp/int.log"
grep -F ", 0 discarded," "$tmp/int.log" || fail "runs in flight discarded despite the grace"
[ "$(outcomes "$tmp/int")" -ge 2 ] || fail "the run in flight was not finished"
resume_finishes "$tmp/int"

# Two campaigns into one folder at once (overlapping shards): each seed runs once; each counts
# the seeds the other ran as taken.
"$sim" "${run[@]}" --seeds 1-8 --jobs 2 --resume --out "$tmp/both" > "$tmp/a.log" &
a=$!
"$sim" "${run[@]}" --seeds 1-8 --jobs 2 --resume --out "$tmp/both" > "$tmp/b.log" &
b=$!
wait "$a" || fail "campaign a failed: $(cat "$tmp/a.log")"
wait "$b" || fail "campaign b failed: $(cat "$tmp/b.log")"
cat "$tmp/a.log" "$tmp/b.log"
ran() { sed -nE 's/^campaign: ([0-9]+) run,.*/\1/p' "$1"; }
kept_before() { sed -nE 's/.* ([0-9]+) kept from before.*/\1/p' "$1"; }
taken() { local t; t=$(sed -nE 's/.* ([0-9]+) taken by another campaign.*/\1/p' "$1"); echo "${t:-0}"; }
for l in "$tmp/a.log" "$tmp/b.log"; do
  grep -F " 0 failed" "$l" || fail "$l: failed runs"
  [ $(( $(ran "$l") + $(kept_before "$l") + $(taken "$l") )) -eq 8 ] || fail "$l: counts do not add up to 8"
  # The summary when it ended: the other's runs still in flight count as running.
  sum=$(sed -nE 's/.*summary.json \(([0-9]+) runs, 0 failed, ([0-9]+) running, 0 missing\)$/\1 + \2/p' "$l")
  [ -n "$sum" ] && [ $((sum)) -eq 8 ] || fail "$l: the summary's runs and running are not the 8 seeds"
done
[ $(( $(ran "$tmp/a.log") + $(ran "$tmp/b.log") )) -eq 8 ] || fail "a seed ran twice or never"
[ "$(field "$tmp/both/summary.json" runs)" -eq 8 ]
echo "ok"
