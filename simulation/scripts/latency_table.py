#!/usr/bin/env python3
"""Touchdown figures of deckland_sim campaigns, in mm, for comparing options on the same seeds.

    latency_table.py DIR... [--seeds A-B]

Reads DIR/seed_*/outcome.json and prints one markdown row per campaign: runs, landed, unsafe,
aborts, touchdown distance from the pad centre p50 / p95 / max (mm, landed runs), |relative
vertical velocity| at touchdown p50 / p95 / max (m/s, runs that touched the deck).
"""
import argparse
import glob
import json
import math
import os


def pct(values, q):
    """Linear-interpolated percentile (numpy's default), without numpy."""
    if not values:
        return math.nan
    v = sorted(values)
    k = (len(v) - 1) * q / 100.0
    lo, hi = math.floor(k), math.ceil(k)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--seeds", help="A-B: only these seeds")
    args = ap.parse_args()
    lo, hi = (int(x) for x in args.seeds.split("-")) if args.seeds else (0, 1 << 62)
    print("| campaign | runs | landed | unsafe | aborts | touchdown distance p50 / p95 / max [mm] "
          "| \\|rel vz\\| p50 / p95 / max [m/s] |")
    print("|---|---|---|---|---|---|---|")
    for d in args.dirs:
        runs = []
        for f in sorted(glob.glob(os.path.join(d, "seed_*", "outcome.json"))):
            with open(f) as fh:
                o = json.load(fh)
            if lo <= o["seed"] <= hi:
                runs.append(o)
        dist = [1000 * o["touchdown_error_m"] for o in runs if o["landed"]]
        vz = [abs(o["first_contact"]["rel_vz_mps"]) for o in runs
              if o.get("first_contact", {}).get("touched_deck")]
        print(f"| {os.path.basename(os.path.normpath(d))} | {len(runs)} | "
              f"{sum(o['landed'] for o in runs)} | {sum(o['unsafe'] for o in runs)} | "
              f"{sum(o['aborts'] for o in runs)} | "
              f"{pct(dist, 50):.2f} / {pct(dist, 95):.2f} / {max(dist, default=math.nan):.2f} | "
              f"{pct(vz, 50):.3f} / {pct(vz, 95):.3f} / {max(vz, default=math.nan):.3f} |")


if __name__ == "__main__":
    main()
