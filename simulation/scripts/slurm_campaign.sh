#!/usr/bin/env bash
# slurm_campaign.sh: a deckland_sim campaign as a Slurm array job of shards and a merge job.
#
#   simulation/scripts/slurm_campaign.sh SCENARIO SEEDS SHARDS OUT [sbatch option...] [-- deckland_sim option...]
#
# Submits an array job of SHARDS tasks (task i runs `deckland_sim --scenario SCENARIO --seeds SEEDS
# --shard i/SHARDS --resume --out OUT`, in a job step, with --jobs the task's CPUs) and a merge job
# that starts when every task has ended well (--dependency=afterok): it writes OUT/summary.json
# and OUT/outcomes.jsonl over the whole range (deckland_sim --resume --collect, which runs nothing
# when every outcome is there) and the report tables, OUT/report.md (campaigns.py report). OUT must
# be on a file system every node sees. The sbatch options go to both jobs (e.g. --partition=P,
# --time=2:00:00, --cpus-per-task=2 for the shards); the deckland_sim options after `--` to every
# deckland_sim (e.g. --no-render, --keep outcome, --pilot scripted). Logs: OUT/slurm/.
#
# Prints "array job J, merge job M". A pre-empted or failed shard leaves its completed runs; the
# merge job then never starts. Submitting the same command again finishes the campaign: every shard
# keeps what is there (--resume) and runs the rest.
# Environment: DECKLAND_SIM (default: the build's deckland_sim beside this source tree).
set -euo pipefail
usage() { sed -n '4p' "$0" | sed 's/^# *//' >&2; exit 2; }
[ $# -ge 4 ] || usage
scenario="$1"; seeds="$2"; shards="$3"; out="$4"; shift 4
here="$(cd "$(dirname "$0")" && pwd)"
src="$(cd "$here/../.." && pwd)"
sim="${DECKLAND_SIM:-$src/build/bin/deckland_sim}"
sbatch_opts=(); sim_opts=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; sim_opts=("$@"); break; fi
  sbatch_opts+=("$1"); shift
done
[ -f "$scenario" ] || { echo "slurm_campaign.sh: SCENARIO: no such file: $scenario" >&2; exit 2; }
[[ "$seeds" =~ ^[0-9]+-[0-9]+$ ]] || { echo "slurm_campaign.sh: SEEDS expects A-B, got '$seeds'" >&2; exit 2; }
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "slurm_campaign.sh: SHARDS expects a number >= 1, got '$shards'" >&2; exit 2; }
[ -x "$sim" ] || { echo "slurm_campaign.sh: no deckland_sim at $sim (build it, or set DECKLAND_SIM)" >&2; exit 2; }
command -v sbatch > /dev/null || { echo "slurm_campaign.sh: sbatch not found (Slurm's client commands)" >&2; exit 2; }
scenario="$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")"
mkdir -p "$out/slurm"
out="$(cd "$out" && pwd)"
q() { printf '%q ' "$@"; }
common="$(q "$sim" --scenario "$scenario" --seeds "$seeds" --resume --out "$out" "${sim_opts[@]}")"
array_id=$(sbatch --parsable --job-name=deckland_shards --array="1-$shards" \
  --output="$out/slurm/shard_%a.log" "${sbatch_opts[@]}" \
  --wrap "exec srun --kill-on-bad-exit=1 $common --jobs \${SLURM_CPUS_PER_TASK:-1} --shard \${SLURM_ARRAY_TASK_ID}/$shards")
array_id="${array_id%%;*}"
merge_id=$(sbatch --parsable --job-name=deckland_merge --dependency="afterok:$array_id" \
  --kill-on-invalid-dep=yes --output="$out/slurm/merge.log" "${sbatch_opts[@]}" \
  --wrap "$common --collect && /usr/bin/python3 $(q "$here/campaigns.py") report $(q "$out") > $(q "$out/report.md")")
merge_id="${merge_id%%;*}"
echo "array job $array_id, merge job $merge_id"
