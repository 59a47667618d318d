#!/usr/bin/env bash
# pad_detector's ~image_transport: raw (the default) runs; an unknown transport is refused with the
# parameter named; compressed runs when its plugin is installed and is refused, named, otherwise.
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

bin="$build/devel/lib/deckland/pad_detector"
pad="_pad:=$src/config/pad.yaml"
fail=0
# Each call under its own node name: private parameters stay on the master.
expect_running() {  # expect_running name [args...]: still up after 10 s, without an error
  local name="$1"; shift
  local out rc
  out=$(timeout 10 "$bin" "__name:=$name" "$pad" "$@" 2>&1); rc=$?
  if [ "$rc" -ne 124 ] || grep -q "ERROR\|FATAL" <<<"$out"; then
    echo "FAIL: pad_detector $* exited $rc:"; echo "$out" | tail -5; fail=1
  else
    echo "ok: pad_detector $* runs"
  fi
}
expect_refusal() {  # expect_refusal "what it must say" name [args...]
  local want="$1" name="$2"; shift 2
  local out rc
  out=$(timeout 20 "$bin" "__name:=$name" "$pad" "$@" 2>&1); rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -eq 124 ] || ! grep -qF -- "$want" <<<"$out"; then
    echo "FAIL: pad_detector $* exited $rc without saying '$want':"; echo "$out" | tail -5; fail=1
  else
    echo "ok: pad_detector $* -> $(grep -F -- "$want" <<<"$out" | head -1)"
  fi
}
expect_running pd_default
expect_running pd_raw _image_transport:=raw
expect_refusal "parameter /pd_unknown/image_transport = 'carrier_pigeon'" pd_unknown \
  _image_transport:=carrier_pigeon
expect_refusal "installed: raw" pd_unknown2 _image_transport:=carrier_pigeon
if rospack plugins --attrib=plugin image_transport 2>/dev/null | grep -q compressed; then
  expect_running pd_compressed _image_transport:=compressed
else
  echo "(the compressed image transport plugin is not installed: it must be refused, named)"
  expect_refusal "parameter /pd_compressed/image_transport = 'compressed'" pd_compressed \
    _image_transport:=compressed
fi
exit $fail
