#!/usr/bin/env bash
# ros_seeds.sh: fly a scenario's seeds through the ROS nodes (roslaunch deckland sim.launch), one
# landing after the other, into the folder layout of a deckland_sim campaign, so that
# `campaigns.py same` compares them with the in-process simulator's landings.
#   simulation/scripts/ros_seeds.sh SCENARIO.yaml A-B OUT [roslaunch args, e.g. autopilot:=mavros]
# Writes OUT/seed_NNNNNN/outcome.json (and the roslaunch log beside it). Needs a build
# (scripts/test or scripts/demo made one). Exit 1 when a landing did not finish.
set -euo pipefail
source "$(dirname "$0")/../../scripts/common.sh"

if [ $# -lt 3 ]; then sed -n '2,7p' "$0"; exit 2; fi
scenario="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
seeds="$2"
out="$(mkdir -p "$3" && cd "$3" && pwd)"
shift 3
first="${seeds%-*}"; last="${seeds#*-}"
if ! [[ "$first" =~ ^[0-9]+$ && "$last" =~ ^[0-9]+$ ]] || [ "$first" -gt "$last" ]; then
  echo "ros_seeds.sh: seeds '$seeds': expected A-B, A <= B" >&2; exit 2
fi
set +u; source "$DECKLAND_BUILD/devel/setup.bash"; set -u
status=0
for seed in $(seq "$first" "$last"); do
  dir="$out/$(printf 'seed_%06d' "$seed")"
  rm -rf "$dir"; mkdir -p "$dir"
  export ROS_HOME="$dir/ros_home"
  port="$(deckland_free_port)"
  timeout 900 roslaunch -p "$port" deckland sim.launch scenario:="$scenario" seed:="$seed" \
      out_dir:="$dir" plots:=false "$@" > "$dir/roslaunch.log" 2>&1 || true
  rm -rf "$dir/ros_home" "$dir"/frame_*.png
  if [ -f "$dir/outcome.json" ]; then
    grep "deck_sim: seed" "$dir/roslaunch.log" || true
  else
    echo "seed $seed: did not finish (see $dir/roslaunch.log)" >&2; status=1
  fi
done
exit "$status"
