# Shell helpers of the campaign tests (campaign_parallel.sh, campaign_slurm.sh,
# campaign_preemption.sh), sourced by them.

# field FILE KEY: the value of KEY in the JSON object of FILE.
field() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }

# same_outcomes DIR_A DIR_B: seeds 1-8 of two campaigns have the same outcome.json but for the
# wall time (fails naming the first seed and the fields that differ).
same_outcomes() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
for seed in range(1, 9):
    a, b = (json.load(open("%s/seed_%06d/outcome.json" % (d, seed))) for d in sys.argv[1:3])
    for o in (a, b):
        o.pop("wall_time_s"); o.pop("real_time_factor")
    if a != b:
        sys.exit("seed %d differs: %s" % (seed, sorted(k for k in a if a[k] != b.get(k))))
print("8 outcomes identical but for the wall time")
PY
}
