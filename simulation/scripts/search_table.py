#!/usr/bin/env python3
"""Search after a loss: deckland_sim campaigns compared on the same seeds.

    search_table.py DIR... [--seeds A-B] [--after T]

Reads DIR/seed_*/outcome.json (or DIR/outcomes.jsonl) and prints one markdown row per campaign: runs, landed, unsafe,
aborts, time to land p50 / p95 (s, landed runs), how many runs lost the pad (a transition into
ascending at or after T s, default 0: the first such one is "the loss"), in which state the pad was
found again (ascending: "pad seen again", inspection: "pad seen"), the time from the loss to that
reacquisition p50 / p95 / max (s, runs that found it; the others are counted as never), and the
seconds spent in ascending and inspection p50 (all runs). From the `transitions` strings of
outcome.json ("41.50 s: descending -> ascending: pad lost").
"""
import argparse
import math
import os
import re

from campaign_outcomes import load_campaign

TRANSITION = re.compile(r"^\s*([-+0-9.eE]+) s: (\w+) -> (\w+): (.*)$")


def pct(values, q):
    """Linear-interpolated percentile (numpy's default), without numpy."""
    if not values:
        return math.nan
    v = sorted(values)
    k = (len(v) - 1) * q / 100.0
    lo, hi = math.floor(k), math.ceil(k)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def loss_and_reacquisition(transitions, after_s):
    """(loss time, reacquisition time or None, state that found it or None); None when no loss."""
    parsed = [m.groups() for m in (TRANSITION.match(t) for t in transitions) if m]
    for i, (t, _, to, _) in enumerate(parsed):
        if to == "ascending" and float(t) >= after_s:
            for t2, frm, to2, why in parsed[i + 1:]:
                if to2 == "holding" and why.startswith("pad seen"):
                    return float(t), float(t2), frm
            return float(t), None, None
    return None


def fmt(x, digits=1):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else "%.*f" % (digits, x)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--seeds", help="A-B: only these seeds")
    ap.add_argument("--after", type=float, default=0.0, help="the loss is the first ascending from this time on, s")
    args = ap.parse_args()
    lo, hi = (int(x) for x in args.seeds.split("-")) if args.seeds else (0, 1 << 62)
    print("| campaign | runs | landed | unsafe | aborts | time to land p50 / p95 [s] | lost | found in "
          "ascending / inspection / never | loss to reacquisition p50 / p95 / max [s] "
          "| ascending / inspection p50 [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for d in args.dirs:
        runs = [o for o in load_campaign(d) if lo <= o.get("seed", -1) <= hi]
        landed = [o for o in runs if o.get("landed")]
        ttl = [o["time_to_land_s"] for o in landed if o.get("time_to_land_s") is not None]
        losses = [loss_and_reacquisition(o.get("transitions", []), args.after) for o in runs]
        lost = [x for x in losses if x is not None]
        found = [x for x in lost if x[1] is not None]
        gaps = [x[1] - x[0] for x in found]
        by = {"ascending": 0, "inspection": 0}
        for x in found:
            by[x[2]] = by.get(x[2], 0) + 1
        asc = [o.get("states", {}).get("ascending", 0.0) for o in runs]
        insp = [o.get("states", {}).get("inspection", 0.0) for o in runs]
        print("| %s | %d | %d | %d | %d | %s / %s | %d | %d / %d / %d | %s / %s / %s | %s / %s |" % (
            os.path.basename(os.path.normpath(d)), len(runs), len(landed),
            sum(1 for o in runs if o.get("unsafe")), sum(int(o.get("aborts", 0)) for o in runs),
            fmt(pct(ttl, 50)), fmt(pct(ttl, 95)), len(lost), by["ascending"], by["inspection"],
            len(lost) - len(found), fmt(pct(gaps, 50)), fmt(pct(gaps, 95)),
            fmt(max(gaps) if gaps else None), fmt(pct(asc, 50)), fmt(pct(insp, 50))))


if __name__ == "__main__":
    main()
