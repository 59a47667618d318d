#!/usr/bin/env bash
# simulation/scripts/campaigns.py: the report's table from outcomes it is given, and the variant
# scenarios of each set (run with a stand-in for deckland_sim that records its arguments).
set -euo pipefail
src="$1"; sim="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
script="$src/simulation/scripts/campaigns.py"
# A campaign of three runs: two landed, one holding high at the time limit.
mkdir -p "$tmp/camp/c"
/usr/bin/python3 - "$tmp/camp/c" <<'PY'
import json, os, sys
d = sys.argv[1]
def run(seed, landed, err, vz, tilt, ttl, state, h, cut_error=None):
    o = {"landed": landed, "unsafe": False, "touchdown_error_m": err, "touchdown_rel_vz_mps": vz,
         "touchdown_deck_tilt_deg": tilt, "time_to_land_s": ttl, "aborts": 0 if landed else 3,
         "seed": seed, "end_reason": "landed" if landed else "time_limit", "final_state": state,
         "final_height_above_deck_m": h, "transitions": ["1.00 s: holding -> compensation: aligned"]}
    if cut_error is not None:
        o["transitions"].append("%.2f s: landing -> landing: motor cut: relative height 0.090 m, "
                                "error %.3f m, relative speed 0.1 m/s" % (ttl, cut_error))
    os.makedirs(f"{d}/seed_{seed:06d}")
    json.dump(o, open(f"{d}/seed_{seed:06d}/outcome.json", "w"))
run(1, True, 0.01, -0.2, 1.0, 24.0, "landing", 0.0, cut_error=0.004)
run(2, True, 0.03, -0.4, 2.0, 26.0, "landing", 0.0, cut_error=0.05)
run(3, False, None, None, None, None, "holding", 3.9)
o = json.load(open(f"{d}/seed_000003/outcome.json"))
o["transitions"] += ["5.00 s: compensation -> ascending: abort 1: pad lost in compensation for over 2.5 s",
                     "9.00 s: compensation -> ascending: abort 2: pad lost in compensation for over 2.5 s",
                     "12.00 s: landing -> holding: abort 3: touchdown refused: pad unseen for 2.9 s; "
                     "gave up after 3 aborts, holding at the safe altitude"]
json.dump(o, open(f"{d}/seed_000003/outcome.json", "w"))
for seed, text, wait in [(1, "20.00 s: landing -> landing: calm window: none within 10 s (x): the best reachable taken", 12.0),
                         (2, "22.00 s: landing -> landing: calm window: fall-back (shaped): no calm window within 10 s (x)", 4.0)]:
    o = json.load(open(f"{d}/seed_{seed:06d}/outcome.json"))
    o["transitions"].append(text)
    o["states"] = {"landing": wait}
    json.dump(o, open(f"{d}/seed_{seed:06d}/outcome.json", "w"))
json.dump({"scenario": "x.yaml", "seeds": {"first": 1, "last": 3}, "real_time_factor": 5.0},
          open(f"{d}/summary.json", "w"))
PY
out=$(/usr/bin/python3 "$script" report "$tmp/camp")
echo "$out"
echo "$out" | grep -F "| c | 3 | 2 (66.7 %) | 0 | 3 | 25.0 / 25.9 | 2.0 / 2.9 / 3.0 | 0.30 / 0.39 / 0.40 |"
echo "$out" | grep -F "1 time_limit in holding, >= 1 m above the deck"
# The same table from DIR/outcomes.jsonl alone (deckland_sim --collect), the seed folders gone; an
# outcomes.jsonl older than summary.json is not read (the folders are).
/usr/bin/python3 -c 'import json,sys; [print(json.dumps(json.load(open(f)))) for f in sys.argv[1:]]' \
  "$tmp"/camp/c/seed_*/outcome.json > "$tmp/camp/c/outcomes.jsonl"
mkdir "$tmp/aside" && mv "$tmp"/camp/c/seed_* "$tmp/aside/"
/usr/bin/python3 "$script" report "$tmp/camp" | grep -F "| c | 3 | 2 (66.7 %) | 0 | 3 | 25.0 / 25.9 | 2.0 / 2.9 / 3.0 | 0.30 / 0.39 / 0.40 |"
mv "$tmp"/aside/seed_* "$tmp/camp/c/"
head -n 2 "$tmp/camp/c/outcomes.jsonl" > "$tmp/camp/c/two.jsonl" && mv "$tmp/camp/c/two.jsonl" "$tmp/camp/c/outcomes.jsonl"
/usr/bin/python3 "$script" report "$tmp/camp" | grep -F "| c | 2 | 2 (100.0 %) |"
touch -d '1 hour ago' "$tmp/camp/c/outcomes.jsonl"
/usr/bin/python3 "$script" report "$tmp/camp" | grep -F "| c | 3 | 2 (66.7 %) |"
rm "$tmp/camp/c/outcomes.jsonl"
# --mm gives the touchdown distance in mm, two decimals.
/usr/bin/python3 "$script" report "$tmp/camp" --mm | grep -F "| 25.0 / 25.9 | 20.00 / 29.00 / 30.00 | 0.30 / 0.39 / 0.40 |"
/usr/bin/python3 "$script" report "$tmp/camp" --mm | grep -F "touchdown distance p50 / p95 / max [mm]"
# --cut-error: the error the cut was decided on against the true touchdown distance (|0.01 -
# 0.004| and |0.03 - 0.05|), over the runs that cut.
/usr/bin/python3 "$script" report "$tmp/camp" --cut-error | grep -F "| c | 2 | 0.013 / 0.019 / 0.020 | 0.020 / 0.029 / 0.030 |"
# --cut-delay: from the first contact to the motor cut, over the runs cut (24.0 - 23.6, 26.0 - 25.4).
/usr/bin/python3 - "$tmp/camp/c" <<'PY'
import json, sys
for seed, contact in [(1, 23.6), (2, 25.4)]:
    f = f"{sys.argv[1]}/seed_{seed:06d}/outcome.json"
    o = json.load(open(f))
    o["touchdown_time_s"] = contact
    json.dump(o, open(f, "w"))
PY
/usr/bin/python3 "$script" report "$tmp/camp" --cut-delay | grep -F "| c | 2 | 0.50 / 0.59 / 0.60 |"
# --aborts: the aborts by the state they left and their reason, figures made #.
/usr/bin/python3 "$script" report "$tmp/camp" --aborts \
  | grep -F "| c | 3 | 1 | 2 in compensation: pad lost in compensation for over # s; 1 in landing: touchdown refused: pad unseen for # s (gave up) |"
# --paired: each campaign against the first, seed for seed. d: seed 1 more level and faster,
# seed 2 less level and slower (tilt changes -0.5 and +0.5, |rel vz| +0.1 and -0.3), seed 3 (not
# landed in either) with 1 abort against 3.
cp -r "$tmp/camp/c" "$tmp/camp/d"
/usr/bin/python3 - "$tmp/camp/d" <<'PY'
import json, sys
for seed, change in [(1, {"touchdown_deck_tilt_deg": 0.5, "touchdown_rel_vz_mps": -0.3}),
                     (2, {"touchdown_deck_tilt_deg": 2.5, "touchdown_rel_vz_mps": -0.1}), (3, {"aborts": 1})]:
    f = f"{sys.argv[1]}/seed_{seed:06d}/outcome.json"
    o = json.load(open(f))
    o.update(change)
    json.dump(o, open(f, "w"))
PY
paired=$(/usr/bin/python3 "$script" report "$tmp/camp/c" "$tmp/camp/d" --paired)
echo "$paired" | grep -F "| campaign, seed for seed against c |"
echo "$paired" | grep -F "| c | 2 | 0 / 0 | +0.000 | 0 / 0 | +0.0000 | 0 / 0 |"
echo "$paired" | grep -F "| d | 2 | 1 / 1 | +0.000 | 1 / 1 | -0.1000 | 0 / 1 |"
rm -r "$tmp/camp/d"
# --calm: |rel vz| and tilt to three figures, the fall-backs, the best reachable taken, the wait.
/usr/bin/python3 "$script" report "$tmp/camp" --calm \
  | grep -F "| c | 3 | 2 | 0 | 0.300 / 0.390 / 0.400 | 1.50 / 1.95 / 2.00 | 1 | 1 | 4.0 / 11.2 |"
# --by-cost: the landed runs' tilt split by the J of the approach flown (seed 1: J 0.5, tilt 1.0;
# seed 2: J 1.5, tilt 2.0; with the limit 2 both are at most it).
/usr/bin/python3 - "$tmp/camp/c" <<'PY'
import json, sys
for seed, j in [(1, 0.5), (2, 1.5)]:
    f = f"{sys.argv[1]}/seed_{seed:06d}/outcome.json"
    o = json.load(open(f))
    o["transitions"].insert(1, "19.00 s: landing -> landing: calm window: final approach for a touchdown at 21.0 s (J %g, heave and tilt)" % j)
    json.dump(o, open(f, "w"))
PY
/usr/bin/python3 "$script" report "$tmp/camp" --by-cost | grep -F "| c | 1 | 1.00 / 1.00 | 1 | 2.00 / 2.00 | 0 | – / – |"
/usr/bin/python3 "$script" report "$tmp/camp" --by-cost 2 | grep -F "| c | 2 | 1.50 / 1.95 | 0 | – / – | 0 | – / – |"
# --windows: seed 1 took the best reachable at 20 s, seed 2 planned a window (J 1.5) at 19 s.
# Seed 1's trajectory in landing from 10 s: the deck level and still until 15 s, then rolled
# 0.05 rad (J 4 with the shipped tilt_scale_rad 0.025): quiet over 4 of the 9 steps before 20 s.
# Seed 2 has no trajectory: no share ("–").
/usr/bin/python3 - "$tmp/camp/c/seed_000001" <<'PY'
import sys
with open(sys.argv[1] + "/trajectory.csv", "w") as f:
    f.write("t_s,deck_z_m,deck_roll_deg,deck_pitch_deg,state\n")
    for t in range(10, 23):
        f.write("%d,0.5,%g,0,landing\n" % (t, 0.0 if t < 15 else 2.8648))
PY
/usr/bin/python3 "$script" report "$tmp/camp" --windows | grep -F "| c | 1 | 2.00 / 2.00 | – | 1 | 1.00 / 1.00 | 44 % |"
# A deck heaving at 0.3 m/s is never quiet (J 2.25 with the shipped speed_scale_mps 0.2); with a
# landing config whose speed_scale_mps is 1 (J 0.09 from the heave) it is quiet until its roll.
/usr/bin/python3 - "$tmp/camp/c/seed_000001" <<'PY'
import sys
with open(sys.argv[1] + "/trajectory.csv", "w") as f:
    f.write("t_s,deck_z_m,deck_roll_deg,deck_pitch_deg,state\n")
    for t in range(10, 23):
        f.write("%d,%g,%g,0,landing\n" % (t, 0.3 * t, 0.0 if t < 15 else 2.8648))
PY
/usr/bin/python3 "$script" report "$tmp/camp" --windows | grep -F "| 1 | 1.00 / 1.00 | 0 % |"
printf 'calm_window:\n  speed_scale_mps: 1.0\n' > "$tmp/slow.yaml"
/usr/bin/python3 "$script" report "$tmp/camp" --windows --landing-config "$tmp/slow.yaml" | grep -F "| 1 | 1.00 / 1.00 | 44 % |"
# A landing config that is not one is refused, naming it.
printf 'calm_window:\n  speed_scale_mps: fast\n' > "$tmp/bad.yaml"
if /usr/bin/python3 "$script" report "$tmp/camp" --windows --landing-config "$tmp/bad.yaml" 2> "$tmp/err"; then exit 1; fi
grep -F -- "--landing-config $tmp/bad.yaml: not a landing config" "$tmp/err"
# A campaign that never planned a calm window (the paper's law): its counts are "–", not 0.
mkdir -p "$tmp/law/p" && cp -r "$tmp/camp/c/seed_000003" "$tmp/law/p/" && cp "$tmp/camp/c/summary.json" "$tmp/law/p/"
/usr/bin/python3 "$script" report "$tmp/law" --calm | grep -F "| p | 1 | 0 | 0 | – / – / – | – / – / – | – | – |"
# --seeds keeps only those runs.
/usr/bin/python3 "$script" report "$tmp/camp" --seeds 1-2 | grep -F "| c | 2 | 2 (100.0 %) |"
# Two variants of one scenario (camp/D/c, camp/W/c): a row each, named with the variant.
mkdir -p "$tmp/var/D" "$tmp/var/W"
cp -r "$tmp/camp/c" "$tmp/var/D/c"
cp -r "$tmp/camp/c" "$tmp/var/W/c"
rm -r "$tmp/var/W/c/seed_000003"
both=$(/usr/bin/python3 "$script" report "$tmp/var/D/c" "$tmp/var/W/c")
echo "$both" | grep -F "| D/c | 3 | 2 (66.7 %) |"
echo "$both" | grep -F "| W/c | 2 | 2 (100.0 %) |"
# The fault set: one campaign per fault, each variant a valid scenario for deckland_sim.
cat > "$tmp/fake_sim" <<'SH'
#!/bin/sh
echo "$@" >> "$(dirname "$0")/calls"
SH
chmod +x "$tmp/fake_sim"
/usr/bin/python3 "$script" run faults --out "$tmp/f" --seeds 1-2 --sim "$tmp/fake_sim" > /dev/null
[ "$(wc -l < "$tmp/calls")" -eq 10 ]
grep -q -- "--seeds 1-2 --jobs 2 --out $tmp/f/fault_latency_150ms --resume" "$tmp/calls"
grep -q "latency_s: 0.15" "$tmp/f/scenarios/fault_latency_150ms.yaml"
# Every variant is a scenario deckland_sim accepts (it refuses a bad one with exit code 2): fly each
# once, fast, without a camera and with the placeholder pilot.
for f in "$tmp"/f/scenarios/*.yaml; do
  "$sim" --scenario "$f" --seed 1 --out "$tmp/r" --no-render --no-plots --frames 0 --pilot scripted > /dev/null \
    || { echo "variant refused: $f"; exit 1; }
done
# The search set: lost_pad and turning, each with pad_motion.search predicted and last_seen.
: > "$tmp/calls"
/usr/bin/python3 "$script" run search --out "$tmp/s" --seeds 1-2 --sim "$tmp/fake_sim" > /dev/null
[ "$(wc -l < "$tmp/calls")" -eq 4 ]
grep -q -- "lost_pad.yaml --seeds 1-2 --jobs 2 --out $tmp/s/lost_pad_last_seen --resume --landing-config $tmp/s/configs/landing_search_last_seen.yaml" "$tmp/calls"
grep -q "search: last_seen" "$tmp/s/configs/landing_search_last_seen.yaml"
grep -q "search: predicted" "$tmp/s/configs/landing_search_predicted.yaml"
# search_table.py: the loss (first ascending from --after on) and the reacquisition from transitions.
mkdir -p "$tmp/lost/l"
/usr/bin/python3 - "$tmp/lost/l" <<'PY'
import json, os, sys
d = sys.argv[1]
def run(seed, landed, ttl, transitions, asc, insp):
    os.makedirs(f"{d}/seed_{seed:06d}")
    json.dump({"seed": seed, "landed": landed, "unsafe": False, "aborts": 0, "time_to_land_s": ttl,
               "transitions": transitions, "states": {"ascending": asc, "inspection": insp}},
              open(f"{d}/seed_{seed:06d}/outcome.json", "w"))
run(1, True, 60.0, ["10.00 s: holding -> ascending: pad lost", "11.00 s: ascending -> holding: pad seen again",
                    "41.50 s: descending -> ascending: pad lost", "46.00 s: ascending -> holding: pad seen again"], 5.5, 0.0)
run(2, True, 80.0, ["41.00 s: descending -> ascending: pad lost", "47.00 s: ascending -> inspection: pad still lost after 6 s",
                    "61.00 s: inspection -> holding: pad seen"], 6.0, 14.0)
run(3, False, None, ["42.00 s: descending -> ascending: pad lost", "48.00 s: ascending -> inspection: pad still lost after 6 s"], 6.0, 90.0)
PY
out=$(/usr/bin/python3 "$src/simulation/scripts/search_table.py" "$tmp/lost/l" --after 40)
echo "$out"
echo "$out" | grep -F "| l | 3 | 2 | 0 | 0 | 70.0 / 79.0 | 3 | 1 / 1 / 1 | 12.2 / 19.2 / 20.0 | 6.0 / 14.0 |"
# The timing set: every shipped scenario with the calm window (the defaults) and the paper's law.
: > "$tmp/calls"
/usr/bin/python3 "$script" run timing --out "$tmp/t" --seeds 1-2 --sim "$tmp/fake_sim" > /dev/null
n=$(ls "$src"/config/scenarios/*.yaml | wc -l)
[ "$(wc -l < "$tmp/calls")" -eq $((2 * n)) ]
grep -q -- "rough.yaml --seeds 1-2 --jobs 2 --out $tmp/t/rough_calm_window --resume$" "$tmp/calls"
grep -q -- "rough.yaml --seeds 1-2 --jobs 2 --out $tmp/t/rough_paper_law --resume --landing-config $src/config/landing_paper.yaml$" "$tmp/calls"
grep -q "touchdown_timing: immediate" "$src/config/landing_paper.yaml"
# same: two builds' flights seed for seed. A copy is the same; a touchdown 5 mm away is the same
# (the tolerance is 1 cm), 2 cm is not; an abort more is not; a missing seed is not.
cp -r "$tmp/camp/c" "$tmp/b_c"
/usr/bin/python3 "$script" same "$tmp/camp/c" "$tmp/b_c" | grep -F "3 runs compared, 0 different, 0 missing"
/usr/bin/python3 - "$tmp/b_c" <<'PY'
import json, sys
f = f"{sys.argv[1]}/seed_000001/outcome.json"
o = json.load(open(f)); o["touchdown_error_m"] += 0.005; json.dump(o, open(f, "w"))
PY
/usr/bin/python3 "$script" same "$tmp/camp/c" "$tmp/b_c" | grep -F "3 runs compared, 0 different"
/usr/bin/python3 - "$tmp/b_c" <<'PY'
import json, sys
f = f"{sys.argv[1]}/seed_000002/outcome.json"
o = json.load(open(f)); o["touchdown_error_m"] += 0.02; json.dump(o, open(f, "w"))
f = f"{sys.argv[1]}/seed_000003/outcome.json"
o = json.load(open(f)); o["aborts"] += 1; json.dump(o, open(f, "w"))
PY
if /usr/bin/python3 "$script" same "$tmp/camp/c" "$tmp/b_c" > "$tmp/same_out"; then exit 1; fi
grep -F "c seed 2: DIFFERENT: touchdown distance 0.030 -> 0.050 m" "$tmp/same_out"
grep -F "c seed 3: DIFFERENT: aborts 3 -> 4" "$tmp/same_out"
grep -F "3 runs compared, 2 different, 0 missing" "$tmp/same_out"
rm -r "$tmp/b_c/seed_000003"
if /usr/bin/python3 "$script" same "$tmp/camp/c" "$tmp/b_c" > "$tmp/same_out"; then exit 1; fi
grep -F "c seed 3: missing from" "$tmp/same_out"
rm -r "$tmp/b_c"
# The regression set: paper, rough and faults with the defaults.
: > "$tmp/calls"
/usr/bin/python3 "$script" run regression --out "$tmp/g" --seeds 1-20 --sim "$tmp/fake_sim" > /dev/null
[ "$(wc -l < "$tmp/calls")" -eq 3 ]
grep -q -- "faults.yaml --seeds 1-20 --jobs 2 --out $tmp/g/faults --resume$" "$tmp/calls"
echo "ok"
