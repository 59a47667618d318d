#!/usr/bin/env bash
# Each node refuses to start on a missing or bad parameter, and names it.
set -uo pipefail
build="$1"; src="$2"
set +u; source "$build/devel/setup.bash"; set -u
export ROS_HOME="$build/test_results/ros_home"; mkdir -p "$ROS_HOME"
source "$src/scripts/common.sh"
port="$(deckland_free_port)"
export ROS_MASTER_URI="http://127.0.0.1:$port"
rosmaster --core -p "$port" >/dev/null 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; wait $master 2>/dev/null' EXIT
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.1; done

fail=0
expect_refusal() {  # expect_refusal "what it must say" node [args...]
  local want="$1"; shift
  local out rc
  out=$(timeout 20 "$@" 2>&1); rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -eq 124 ] || ! grep -qF -- "$want" <<<"$out"; then
    echo "FAIL: '$*' exited $rc without saying '$want':"; echo "$out" | tail -5; fail=1
  else
    echo "ok: $* -> $(grep -F -- "$want" <<<"$out" | head -1)"
  fi
}
bin="$build/devel/lib/deckland"
expect_refusal "missing parameter /pad_detector/pad" "$bin/pad_detector"
# (Private parameters stay on the master: each call below sets only what it tests, in an order
# where no earlier value hides a later refusal.)
# The nodelet form refuses the same way (the loader reports why and exits non-zero).
nodelet_bin=$(catkin_find --first-only --libexec nodelet nodelet)  # what `rosrun nodelet nodelet` runs
expect_refusal "missing parameter /pad_detector/pad" "$nodelet_bin" standalone deckland/PadDetectorNodelet __name:=pad_detector
expect_refusal "cannot open '/nonexistent.yaml'" "$bin/pad_detector" _pad:=/nonexistent.yaml
printf 'tags:\n  - {id: 0, size: -1, position: [0, 0, 0]}\n' > "$ROS_HOME/bad_pad.yaml"
expect_refusal "tags[0].size" "$bin/pad_detector" _pad:="$ROS_HOME/bad_pad.yaml"
expect_refusal "missing parameter /landing/mission" "$bin/landing"
printf 'takeoff 3\nfly 1 2\n' > "$ROS_HOME/bad.mission"
expect_refusal "bad.mission:2" "$bin/landing" _mission:="$ROS_HOME/bad.mission"
expect_refusal "/landing/rate_hz" "$bin/landing" _mission:="$src/config/land.mission" _rate_hz:=-3.0
expect_refusal "/landing/track_max_poses" "$bin/landing" _mission:="$src/config/land.mission" _rate_hz:=30.0 _track_max_poses:=-1
expect_refusal "/range_filter/max_age_s" "$bin/range_filter" _max_age_s:=abc
expect_refusal "/sensor_mounts/mounts" "$bin/sensor_mounts"
exit $fail
