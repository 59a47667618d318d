"""The outcomes of a campaign folder, for the report scripts (campaigns.py, search_table.py).

A campaign folder holds DIR/seed_NNNNNN/outcome.json per run and, when the campaign was run with
`--collect`, DIR/outcomes.jsonl: the same outcomes, one JSON object a line. The file is read in
place of the seed folders when it is at least as new as DIR/summary.json (each campaign writes
the summary first, then the file), so that a campaign run again without `--collect` is read from
its folders.
"""
import glob
import json
import os


def _jsonl_is_current(d):
    jsonl, summary = os.path.join(d, "outcomes.jsonl"), os.path.join(d, "summary.json")
    if not os.path.isfile(jsonl):
        return False
    return not os.path.isfile(summary) or os.path.getmtime(jsonl) >= os.path.getmtime(summary)


def load_campaign(d):
    """The outcomes of campaign folder d in seed order, each with "_dir": its run's folder (where
    trajectory.csv is, when the run kept it)."""
    runs = []
    if _jsonl_is_current(d):
        with open(os.path.join(d, "outcomes.jsonl")) as fh:
            for line in fh:
                if line.strip():
                    runs.append(json.loads(line))
        for o in runs:
            o["_dir"] = os.path.join(d, "seed_%06d" % o["seed"])
        return sorted(runs, key=lambda o: o["seed"])
    for f in sorted(glob.glob(os.path.join(d, "seed_*", "outcome.json"))):
        with open(f) as fh:
            runs.append(json.load(fh))
        runs[-1]["_dir"] = os.path.dirname(f)
    return runs


def has_runs(d):
    """True when folder d holds a campaign's runs (seed folders, or outcomes.jsonl)."""
    return os.path.isfile(os.path.join(d, "outcomes.jsonl")) or \
        bool(glob.glob(os.path.join(d, "seed_*", "outcome.json")))
