#!/usr/bin/env bash
# Bad command lines and malformed files given to deckland_sim, deckland_estimate and deckland_pad
# (docs/robustness.md): each case must fail fast with the documented exit code and a message that
# names the file, line and field (or the option). Usage: bad_input.sh TOOLS_DIR SOURCE_DIR
set -u
tools="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0

# expect NAME RC PATTERN CMD...: CMD exits with RC ("nonzero": any but 0) within 120 s, and its
# output (stdout and stderr) holds PATTERN (a fixed string).
expect() {
  local name="$1" rc_expected="$2" pattern="$3"
  shift 3
  local out rc
  out="$(timeout 120 "$@" 2>&1)"
  rc=$?
  local ok=1
  if [ "$rc_expected" = nonzero ]; then
    { [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ]; } || ok=0
  else
    [ "$rc" -eq "$rc_expected" ] || ok=0
  fi
  grep -qF -- "$pattern" <<<"$out" || ok=0
  if [ "$ok" = 1 ]; then
    echo "ok   $name (exit $rc): $(head -n 1 <<<"$out")"
  else
    echo "FAIL $name: expected exit $rc_expected and '$pattern', got exit $rc:"
    sed 's/^/     /' <<<"$out" | head -n 10
    failures=$((failures + 1))
  fi
}

sim="$tools/deckland_sim"
estimate="$tools/deckland_estimate"
padtool="$tools/deckland_pad"
cfg="$src/config"
calm="$cfg/scenarios/calm.yaml"

# --- malformed files -----------------------------------------------------------------------------
printf 'seed: 3\nsea:\n  heave_peak_to_peak_m: 0.5\n  swell: 2\n' > unknown_key.yaml
printf 'seed: 3\nsea:\n  heave_peak_to_peak_m: high\n' > wrong_type.yaml
printf 'seed: 3\nsea:\n  heave_peak_to_peak_m: 25\n' > out_of_range.yaml
printf 'seed: 3\nsea: [1, 2\n' > syntax.yaml
printf 'seed: 3\nseed: 4\n' > duplicate_key.yaml
printf 'pad: nowhere.yaml\n' > missing_pad.yaml
printf 'mission: bad.mission\n' > bad_mission_ref.yaml
printf 'takeoff 2\nfly 1 2\n' > bad.mission
printf 'pad: bad_pad.yaml\n' > bad_pad_ref.yaml
printf 'tags:\n  - {id: 0, size: 0.2, position: [0, 0, 0]}\n  - {id: 0, size: 0.2, position: [1, 1, 0]}\n' > bad_pad.yaml
printf 'camera: bad_camera.yaml\n' > bad_camera_ref.yaml
printf 'image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [530, 0, 900, 0, 530, 240, 0, 0, 1]}\n' > bad_camera.yaml
printf 'landing:\n  cut_height_m: 0.9\n' > bad_landing.yaml
printf 'estimator:\n  method: average\n' > bad_perception.yaml
: > empty.yaml
printf 'not an image\n' > not_an_image.png

expect sim_scenario_unknown_key 2 "unknown_key.yaml:4: sea.swell: unknown key" "$sim" --scenario unknown_key.yaml --out o
expect sim_scenario_wrong_type 2 "wrong_type.yaml:3: sea.heave_peak_to_peak_m: expected m, got 'high'" "$sim" --scenario wrong_type.yaml --out o
expect sim_scenario_out_of_range 2 "out_of_range.yaml:3: sea.heave_peak_to_peak_m: expected a value in [0, 10], got 25" "$sim" --scenario out_of_range.yaml --out o
expect sim_scenario_syntax 2 "syntax.yaml:3: not valid YAML: end of sequence flow not found" "$sim" --scenario syntax.yaml --out o
expect sim_scenario_duplicate_key 2 "duplicate_key.yaml:2: seed: duplicate key (first given on line 1)" "$sim" --scenario duplicate_key.yaml --out o
expect sim_scenario_missing_pad 2 "missing_pad.yaml:1: pad: no such file: $work/nowhere.yaml" "$sim" --scenario missing_pad.yaml --out o
expect sim_scenario_bad_pad 2 "bad_pad.yaml:3: tags[1].id: duplicate id 0" "$sim" --scenario bad_pad_ref.yaml --out o
expect sim_scenario_bad_camera 2 "bad_camera.yaml:3: camera_matrix: expected the principal point inside the image" "$sim" --scenario bad_camera_ref.yaml --out o
expect sim_scenario_bad_mission 2 "bad.mission:2: expected a task (takeoff, climb, cruise, descend, land), got 'fly'" "$sim" --scenario bad_mission_ref.yaml --out o
expect sim_bad_landing_config 2 "bad_landing.yaml:2: landing.cut_height_m" "$sim" --scenario "$calm" --landing-config bad_landing.yaml --out o --no-plots
expect sim_bad_perception_config 2 "bad_perception.yaml:2: estimator.method" "$sim" --scenario "$calm" --perception-config bad_perception.yaml --out o --no-plots
expect sim_scenario_missing_file nonzero "--scenario: File does not exist: nowhere.yaml" "$sim" --scenario nowhere.yaml

# --- deckland_sim's command line -----------------------------------------------------------------
expect sim_no_arguments nonzero "--scenario is required" "$sim"
expect sim_unknown_option nonzero "The following arguments were not expected" "$sim" --scenario "$calm" --sea 3
expect sim_negative_seed nonzero "--seed: Value -3 not in range" "$sim" --scenario "$calm" --seed -3 --out o
expect sim_seed_not_a_number nonzero "--seed" "$sim" --scenario "$calm" --seed seven --out o
expect sim_seeds_reversed 2 "--seeds expects A-B with A <= B, got '5-2'" "$sim" --scenario "$calm" --seeds 5-2 --out o
expect sim_seeds_malformed 2 "--seeds expects A-B with A <= B, got '1..4'" "$sim" --scenario "$calm" --seeds 1..4 --out o
expect sim_seeds_overflow 2 "--seeds expects A-B with A <= B, got '99999999999999999999-1'" "$sim" --scenario "$calm" --seeds 99999999999999999999-1 --out o
expect sim_shard_beyond 2 "--shard expects i/n with 1 <= i <= n, got '3/2'" "$sim" --scenario "$calm" --seeds 1-2 --shard 3/2 --out o
expect sim_shard_zero 2 "--shard expects i/n with 1 <= i <= n, got '0/2'" "$sim" --scenario "$calm" --seeds 1-2 --shard 0/2 --out o
expect sim_shard_overflow 2 "--shard expects i/n with 1 <= i <= n, got '1/99999999999'" "$sim" --scenario "$calm" --seeds 1-2 --shard 1/99999999999 --out o
expect sim_jobs_zero nonzero "--jobs: Value 0 not in range 1 to 1024" "$sim" --scenario "$calm" --seeds 1-2 --jobs 0 --out o
expect sim_campaign_without_out 2 "a campaign needs --out DIR" "$sim" --scenario "$calm" --seeds 1-2
expect sim_unknown_pilot nonzero "--pilot: human not in {deckland,scripted}" "$sim" --scenario "$calm" --pilot human

# --- deckland_estimate ---------------------------------------------------------------------------
expect estimate_no_pad nonzero "--pad is required" "$estimate" --camera "$cfg/camera.yaml" x.png
expect estimate_empty_pad 2 "empty.yaml: the pad file is empty" "$estimate" --pad empty.yaml --camera "$cfg/camera.yaml" x.png
expect estimate_duplicate_ids 2 "bad_pad.yaml:3: tags[1].id: duplicate id 0 (also tags[0])" "$estimate" --pad bad_pad.yaml --camera "$cfg/camera.yaml" x.png
expect estimate_bad_camera 2 "bad_camera.yaml:3: camera_matrix: expected the principal point inside the image" "$estimate" --pad "$cfg/pad.yaml" --camera bad_camera.yaml x.png
expect estimate_empty_camera 2 "empty.yaml: the camera file is empty" "$estimate" --pad "$cfg/pad.yaml" --camera empty.yaml x.png
expect estimate_no_images nonzero "images is required" "$estimate" --pad "$cfg/pad.yaml" --camera "$cfg/camera.yaml"
expect estimate_not_an_image 1 "\"error\"" "$estimate" --pad "$cfg/pad.yaml" --camera "$cfg/camera.yaml" not_an_image.png
expect estimate_bad_decimation 2 "decimation" "$estimate" --pad "$cfg/pad.yaml" --camera "$cfg/camera.yaml" --decimation 0 not_an_image.png

# --- deckland_pad --------------------------------------------------------------------------------
expect pad_duplicate_ids 1 "bad_pad.yaml:3: tags[1].id: duplicate id 0" "$padtool" --pad bad_pad.yaml --out pad.png
expect pad_duplicate_key 1 "duplicate_key.yaml:2: seed: duplicate key" "$padtool" --pad duplicate_key.yaml --out pad.png
expect pad_empty 1 "empty.yaml: the pad file is empty" "$padtool" --pad empty.yaml --out pad.png
expect pad_camera_given_as_pad 1 "camera.yaml:4: tags: missing; expected a list of tags" "$padtool" --pad "$cfg/camera.yaml" --out pad.png
expect pad_bad_extension 2 "--out pad.jpg: expected a .png or .svg file name" "$padtool" --pad "$cfg/pad.yaml" --out pad.jpg
expect pad_dpi_out_of_range nonzero "--dpi: Value 5 not in range" "$padtool" --pad "$cfg/pad.yaml" --out pad.png --dpi 5

if [ "$failures" -ne 0 ]; then
  echo "$failures case(s) failed"
  exit 1
fi
echo "all cases refused as documented"
