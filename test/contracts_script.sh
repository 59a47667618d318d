#!/usr/bin/env bash
# tools/check_contracts.py on small fixtures (test/fixtures/contracts/): the good files pass, and
# each broken copy fails with its problem named.
set -euo pipefail
src="$1"
checker="$src/tools/check_contracts.py"
fx="$src/test/fixtures/contracts"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0

passes() {  # passes KIND PATH...
  local out
  if ! out="$(/usr/bin/python3 "$checker" "$@" 2>&1)"; then
    echo "FAIL: check_contracts.py $* should pass, it said:"; echo "$out"; failures=$((failures + 1))
  else
    echo "ok: $* passes"
  fi
}
fails() {  # fails 'EXPECTED MESSAGE' KIND PATH...
  local want="$1" out rc=0; shift
  out="$(/usr/bin/python3 "$checker" "$@" 2>&1)" || rc=$?
  if [ "$rc" -ne 1 ] || ! grep -qF -- "$want" <<<"$out"; then
    echo "FAIL: check_contracts.py $* should exit 1 naming '$want'; exit $rc, it said:"
    echo "$out"; failures=$((failures + 1))
  else
    echo "ok: $* fails: $(grep -F -- "$want" <<<"$out" | head -1)"
  fi
}
# edit IN OUT PYTHON: OUT is IN's JSON with the Python statement applied to it (`o`).
edit() {
  /usr/bin/python3 - "$1" "$2" "$3" <<'PY'
import json, sys
o = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(o, open(sys.argv[2], "w"), indent=2)
PY
}

# Outcomes.
passes outcome "$fx/outcome_landed.json"
passes outcome "$fx/outcome_not_landed.json"
edit "$fx/outcome_landed.json" "$tmp/no_aborts.json" 'del o["aborts"]'
fails 'missing field `aborts`' outcome "$tmp/no_aborts.json"
edit "$fx/outcome_landed.json" "$tmp/no_states.json" 'del o["states"]'
fails 'missing field `states`' outcome "$tmp/no_states.json"
edit "$fx/outcome_landed.json" "$tmp/landed_null.json" 'o["touchdown_error_m"] = None'
fails '`touchdown_error_m` is null although the run landed' outcome "$tmp/landed_null.json"
edit "$fx/outcome_not_landed.json" "$tmp/not_landed_figure.json" 'o["time_to_land_s"] = 30.0'
fails '`time_to_land_s` is 30.0 although the run did not land' outcome "$tmp/not_landed_figure.json"
edit "$fx/outcome_landed.json" "$tmp/state_key.json" 'o["states"]["Holding"] = o["states"].pop("holding")'
fails '`states` has `Holding`' outcome "$tmp/state_key.json"
edit "$fx/outcome_landed.json" "$tmp/state_missing.json" 'del o["states"]["compensation"]'
fails '`states` lacks the state `compensation`' outcome "$tmp/state_missing.json"
edit "$fx/outcome_landed.json" "$tmp/state_renamed.json" 'o["states"]["hover"] = o["states"].pop("holding")'
fails '`states` lacks the state `holding`' outcome "$tmp/state_renamed.json"
edit "$fx/outcome_landed.json" "$tmp/state_negative.json" 'o["states"]["landing"] = -1.0'
fails '`states.landing` should be seconds' outcome "$tmp/state_negative.json"
edit "$fx/outcome_landed.json" "$tmp/state_overlong.json" 'o["states"]["holding"] = 100.0'
fails 'exceeds `sim_time_s`' outcome "$tmp/state_overlong.json"
edit "$fx/outcome_landed.json" "$tmp/bool_aborts.json" 'o["aborts"] = True'
fails '`aborts` should be an int' outcome "$tmp/bool_aborts.json"
edit "$fx/outcome_landed.json" "$tmp/string_landed.json" 'o["landed"] = "yes"'
fails '`landed` should be a bool' outcome "$tmp/string_landed.json"
# A folder is searched: every outcome.json below it is checked, and there must be one.
mkdir -p "$tmp/runs/a" "$tmp/runs/b/c" "$tmp/empty"
cp "$fx/outcome_landed.json" "$tmp/runs/a/outcome.json"
cp "$fx/outcome_not_landed.json" "$tmp/runs/b/c/outcome.json"
passes outcome "$tmp/runs"
cp "$tmp/state_key.json" "$tmp/runs/b/outcome.json"
fails 'runs/b/outcome.json: `states` has `Holding`' outcome "$tmp/runs"
fails 'no outcome.json' outcome "$tmp/empty"

# deckland_estimate's lines.
passes estimate "$fx/estimate.jsonl"
sed 's/"method":"joint",//' "$fx/estimate.jsonl" > "$tmp/no_method.jsonl"
fails 'no_method.jsonl:1: missing field `method`' estimate "$tmp/no_method.jsonl"
sed '1s/"t":\[0.01,-0.02,4.0\]/"t":[0.01,4.0]/' "$fx/estimate.jsonl" > "$tmp/short_t.jsonl"
fails '`pose.t` should be 3 numbers' estimate "$tmp/short_t.jsonl"
sed '1s/"q":\[0.0,1.0,0.0,0.0\]/"q":[0.0,2.0,0.0,0.0]/' "$fx/estimate.jsonl" > "$tmp/bad_q.jsonl"
fails 'not a unit quaternion' estimate "$tmp/bad_q.jsonl"
printf '%s\nnot json\n' "$(head -1 "$fx/estimate.jsonl")" > "$tmp/not_json.jsonl"
fails 'not_json.jsonl:2: not a JSON object' estimate "$tmp/not_json.jsonl"

# A campaign: its summary alone, then against its seeds' outcomes.
passes summary "$fx/summary.json"
mkdir -p "$tmp/campaign/seed_000001" "$tmp/campaign/seed_000002"
cp "$fx/summary.json" "$tmp/campaign/summary.json"
cp "$fx/outcome_landed.json" "$tmp/campaign/seed_000001/outcome.json"
cp "$fx/outcome_not_landed.json" "$tmp/campaign/seed_000002/outcome.json"
passes summary "$tmp/campaign/summary.json"
passes summary "$fx/summary.json" "$tmp/campaign"
edit "$fx/summary.json" "$tmp/rate.json" 'o["success_rate"] = 0.75'
fails '`success_rate` 0.75 is not landed / runs' summary "$tmp/rate.json"
edit "$fx/summary.json" "$tmp/no_rtf.json" 'del o["real_time_factor"]'
fails 'missing field `real_time_factor`' summary "$tmp/no_rtf.json"
edit "$fx/summary.json" "$tmp/order.json" 'o["touchdown_error_m"]["p95"] = 0.01'
fails 'median <= p95 <= max does not hold' summary "$tmp/order.json"
# Self-consistent, but not what the outcomes say.
edit "$fx/summary.json" "$tmp/campaign/summary.json" 'o["unsafe_count"] = 1; o["unsafe_seeds"] = [2]'
fails '`unsafe_count` is 1, the outcomes give 0' summary "$tmp/campaign/summary.json"
edit "$fx/summary.json" "$tmp/campaign/summary.json" 'o["touchdown_error_m"].update(median=0.05, p95=0.05, mean=0.05, max=0.05)'
fails '`touchdown_error_m.median` is 0.05, the outcomes give 0.042' summary "$tmp/campaign/summary.json"
edit "$fx/summary.json" "$tmp/campaign/summary.json" 'o["wall_time_s"] = 145.0; o["real_time_factor"] = 2.0'
fails '`wall_time_s` 145.0 is not the outcomes' summary "$tmp/campaign/summary.json"

# A bad command line: exit 2.
rc=0; /usr/bin/python3 "$checker" outcomes x > /dev/null 2>&1 || rc=$?
if [ "$rc" -ne 2 ]; then echo "FAIL: an unknown subcommand exits $rc, not 2"; failures=$((failures + 1)); fi

if [ "$failures" -gt 0 ]; then echo "$failures check(s) of check_contracts.py failed"; exit 1; fi
echo "check_contracts.py: every fixture judged as expected"
