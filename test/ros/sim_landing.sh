#!/usr/bin/env bash
# roslaunch of the whole closed loop (sim.launch, the paper's scenario, headless): it lands within
# its time limit, its outcome holds to the contract (with the landing node's transitions), and its
# topics run at their rates (sim time).
set -euo pipefail
# A 3rd argument `nodelet` runs pad_detector as the nodelet (sim.launch nodelet:=true).
build="$1"; src="$2"; variant="${3:-node}"
set +u; source "$build/devel/setup.bash"; set -u
export ROS_HOME="$build/test_results/ros_home"; mkdir -p "$ROS_HOME"
out="$build/test/sim_launch_out"; nodelet=false
if [ "$variant" = nodelet ]; then out="$build/test/sim_launch_nodelet_out"; nodelet=true; fi
rm -rf "$out"; mkdir -p "$out"
source "$src/scripts/common.sh"
port="$(deckland_free_port)"
timeout 600 roslaunch -p "$port" deckland sim_landing.launch out_dir:="$out" nodelet:="$nodelet" > "$out/roslaunch.log" 2>&1 || true
grep -E "deck_sim: seed" "$out/roslaunch.log" || { tail -30 "$out/roslaunch.log"; exit 1; }
/usr/bin/python3 "$src/tools/check_contracts.py" outcome "$out/outcome.json"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
o = json.load(open(out + "/outcome.json"))
r = json.load(open(out + "/rates.json"))["rates_hz"]
print("outcome:", {k: o[k] for k in ("landed", "unsafe", "touchdown_error_m", "time_to_land_s")})
print("rates (Hz, sim time):", {k: round(v, 1) for k, v in r.items()})
ok = o["landed"] and not o["unsafe"] and o["sim_time_s"] < 240
# The landing node's transitions, as it reported them, end in the motor cut.
if not any("-> landing: motor cut" in t for t in o["transitions"]):
    print("transitions: no motor cut in", o["transitions"][-3:])
    ok = False
for topic, want in (("image", 27), ("range", 27), ("odometry", 27), ("pad_detection", 27),
                    ("relative_height", 27), ("setpoint", 27), ("ground_truth/base_link", 27),
                    ("ground_truth/pad", 27)):
    if r.get(topic, 0) < want:
        print(f"{topic}: {r.get(topic, 0):.1f} Hz, expected >= {want}")
        ok = False
sys.exit(0 if ok else 1)
PY
