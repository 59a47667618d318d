#!/usr/bin/env bash
# roslaunch of the closed loop through MAVROS's interface (sim.launch autopilot:=mavros: deck_sim's
# simulated PX4 + MAVROS, robot.launch's wiring, sim_ground_station), one scenario per variant:
#   lands     the paper's scenario lands: armed and OFFBOARD from the ground station, the motors
#             stopped by the disarm command on the deck
#   takeover  the pilot takes over (POSCTL) for 2 s when the landing reports compensation, then
#             gives OFFBOARD back: no offboard setpoint is followed meanwhile, the landing node
#             holds the vehicle where it is (paused), resumes and lands or ends safe
#   give_up   one attempt of 3 s, no second chance: the give-up action reaches set_mode
#             (AUTO.LOITER) and the vehicle ends holding, safe
#   disarm    calm sea: the motor cut comes through cmd/command (400, param1 0) only on the deck
# Each writes its outcome (held to the contract) to build/test/sim_mavros_<variant>_out.
set -euo pipefail
build="$1"; src="$2"; variant="$3"
set +u; source "$build/devel/setup.bash"; set -u
export ROS_HOME="$build/test_results/ros_home"; mkdir -p "$ROS_HOME"
out="$build/test/sim_mavros_${variant}_out"
rm -rf "$out"; mkdir -p "$out"
args=()
case "$variant" in
  lands|disarm) ;;
  takeover) args+=(takeover_state:=compensation takeover_s:=2.0) ;;
  give_up) args+=(scenario:="$src/test/ros/give_up.yaml"
                  landing_config:="$src/test/ros/landing_give_up.yaml") ;;
  *) echo "unknown variant $variant"; exit 2 ;;
esac
[ "$variant" = disarm ] && args+=(scenario:="$src/config/scenarios/calm.yaml")
source "$src/scripts/common.sh"
port="$(deckland_free_port)"
timeout 800 roslaunch -p "$port" deckland sim_mavros.launch out_dir:="$out" "${args[@]}" \
  > "$out/roslaunch.log" 2>&1 || true
grep -E "deck_sim: seed" "$out/roslaunch.log" || { tail -40 "$out/roslaunch.log"; exit 1; }
/usr/bin/python3 "$src/tools/check_contracts.py" outcome "$out/outcome.json"
/usr/bin/python3 - "$out" "$variant" <<'PY'
import json, sys
out, variant = sys.argv[1], sys.argv[2]
o = json.load(open(out + "/outcome.json"))
a, ev = o["autopilot"], o["autopilot_events"]
print("outcome:", {k: o[k] for k in ("landed", "unsafe", "end_reason", "final_state", "aborts")})
print("autopilot:", a)
for e in ev:
    print(f"  {e['t_s']:7.2f} s  {e['text']}")
problems = []
def need(ok, what):
    if not ok:
        problems.append(what)
def at(text):
    return [e["t_s"] for e in ev if text in e["text"]]
need(a["interface"] == "mavros", "interface mavros")
need(at("cmd/arming: arm: accepted"), "armed through cmd/arming")
need(at("-> OFFBOARD"), "switched to OFFBOARD")
need(a["offboard_setpoints_followed_outside_offboard"] == 0, "no setpoint followed outside OFFBOARD")
need(not o["unsafe"], "safe")
disarms = [e for e in ev if "cmd/command 400" in e["text"] and "disarm" in e["text"]]
for e in disarms:
    need("refused" not in e["text"] or "forced" not in e["text"], f"forced disarm refused: {e['text']}")
if a["motors_stopped_by"] == "disarm_command":
    need(a["disarm_true_height_m"] is not None and a["disarm_true_height_m"] < 0.15,
         f"disarmed on the deck (true height {a['disarm_true_height_m']} m)")
if variant in ("lands", "disarm"):
    need(o["landed"], "landed")
    need(a["motor_cut_by_disarm_command"], "the motor cut came through the disarm command")
    need(disarms, "cmd/command 400 disarm called")
if variant == "takeover":
    left, back = at("-> POSCTL"), [t for t in at("-> OFFBOARD")]
    need(left, "the pilot took over (POSCTL)")
    need(left and any(t > left[0] for t in back), "OFFBOARD again after the takeover")
    need(a["offboard_setpoints_ignored"] > 0, "setpoints streamed while not in OFFBOARD")
    need(a["max_ignored_setpoint_offset_m"] < 0.5,
         f"the setpoints outside OFFBOARD hold the vehicle where it is "
         f"({a['max_ignored_setpoint_offset_m']:.2f} m off)")
    need(o["states"].get("paused", 0) > 0, "the landing reported paused")
    need(o["landed"] or o["final_height_above_deck_m"] > 0.5, "landed, or ended in the air, safe")
if variant == "give_up":
    gave = at("set_mode AUTO.LOITER: accepted") + at("set_mode AUTO.LAND: accepted") + \
        at("set_mode AUTO.RTL: accepted")
    need(gave, "the give-up action reached set_mode")
    need(not o["landed"], "not landed (gave up)")
    need(a["motors_stopped_by"] is None, "the motors never stopped")
for p in problems:
    print("FAILED:", p)
sys.exit(1 if problems else 0)
PY
