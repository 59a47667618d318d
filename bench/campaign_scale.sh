#!/usr/bin/env bash
# bench/campaign_scale.sh BUILD OUT [SEEDS]: the figures of docs/perf.md "Campaigns at scale".
#   - cost per seed of every shipped scenario: a campaign of SEEDS (default 1-2) with --jobs 2,
#     rendered and flown by the library's pilot; wall time per seed and Σ sim / Σ wall of the runs;
#   - memory: peak resident set of one landing (a campaign's worker is one landing) and of a
#     campaign's parent process;
#   - disk per seed of paper.yaml seeds 1-4 with --keep all, failed and outcome.
# Prints markdown tables. Runs at most 2 processes at a time.
set -euo pipefail
build="$1"; out="$2"; seeds="${3:-1-2}"
src="$(cd "$(dirname "$0")/.." && pwd)"
sim="$build/bin/deckland_sim"
mkdir -p "$out"
n_seeds=$(( ${seeds#*-} - ${seeds%-*} + 1 ))
field() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
now() { date +%s.%N; }
echo "commit $(git -C "$src" rev-parse --short HEAD), $(nproc) cores, load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| scenario | seeds | landed | wall per seed [s] | Σ sim / Σ wall |"
echo "|---|---|---|---|---|"
for f in "$src"/config/scenarios/*.yaml; do
  name=$(basename "$f" .yaml)
  rm -rf "$out/cost_$name"
  t0=$(now)
  "$sim" --scenario "$f" --seeds "$seeds" --jobs 2 --keep outcome --out "$out/cost_$name" > /dev/null || true
  t1=$(now)
  s="$out/cost_$name/summary.json"
  awk -v n="$name" -v k="$n_seeds" -v l="$(field "$s" landed)" -v a="$t0" -v b="$t1" \
      -v r="$(field "$s" real_time_factor)" 'BEGIN { printf "| %s | %d | %s | %.1f | %.1f |\n", n, k, l, (b - a) / k, r }'
done
echo
paper="$src/config/scenarios/paper.yaml"
rm -rf "$out/mem_one" "$out/mem_campaign"
/usr/bin/time -f "%M" -o "$out/mem_one.kb" "$sim" --scenario "$paper" --seed 1 --no-plots --frames 0 --out "$out/mem_one" > /dev/null
# A campaign of one seed: time's %M is the largest resident set of the process and of the children
# it waited for (its worker).
/usr/bin/time -f "%M" -o "$out/mem_campaign.kb" "$sim" --scenario "$paper" --seeds 1-1 --keep outcome --out "$out/mem_campaign" > /dev/null
echo "peak resident set: one landing $(( $(tail -n 1 "$out/mem_one.kb") / 1024 )) MB; a campaign of one seed (its parent or its worker, the larger) $(( $(tail -n 1 "$out/mem_campaign.kb") / 1024 )) MB"
echo
echo "| --keep | paper.yaml seeds | landed | disk per seed [kB] | files per seed |"
echo "|---|---|---|---|---|"
for keep in all failed outcome; do
  d="$out/keep_$keep"
  rm -rf "$d"
  "$sim" --scenario "$paper" --seeds 1-4 --jobs 2 --keep "$keep" --out "$d" > /dev/null || true
  kb=$(du -sk --apparent-size "$d"/seed_* | awk '{s += $1} END {print s}')
  files=$(find "$d"/seed_* -type f | wc -l)
  awk -v k="$keep" -v l="$(field "$d/summary.json" landed)" -v kb="$kb" -v f="$files" \
      'BEGIN { printf "| %s | 4 | %s | %.0f | %.2f |\n", k, l, kb / 4, f / 4 }'
done
