#!/usr/bin/python3
"""Campaign sets of deckland_sim and their report (tables for docs/results.md, plots).

    campaigns.py run SET --out ROOT [--seeds A-B] [--jobs J] [--sim PATH] [--only NAME,...]
    campaigns.py same BEFORE AFTER [--tolerance-m M]
    campaigns.py report DIR... [--seeds A-B] [--figures DIR] [--mm] [--cut-error] [--aborts] [--calm] [--by-cost [LIMIT]]
                           [--windows [--landing-config FILE]] [--cut-delay] [--paired]

SET is one of:
  scenarios   every shipped scenario (config/scenarios/*.yaml) with the package's defaults
  sea         the sea-state sweep: paper.yaml with 0.25 m to 1.5 m of peak-to-peak heave, roll and
              pitch amplitudes growing with it up to 10 deg
  faults      paper.yaml with each fault alone, and all of them together
  compare     paper.yaml and rough.yaml flown four ways on the same seeds: joint pose or the
              paper's area-weighted fusion, PI law or PBVS look-and-move
  search      lost_pad.yaml and turning.yaml with pad_motion.search predicted (the default) and
              last_seen (the paper's search, feed-forward and intercept kept), on the same seeds
  timing      every shipped scenario with landing.touchdown_timing calm_window (the default) and
              immediate (the paper's law, config/landing_paper.yaml), on the same seeds
  regression  paper.yaml, rough.yaml and faults.yaml with the defaults: flown by two builds and
              compared with `same`, it shows that a change kept the flights as they were

Every campaign of a set is `deckland_sim --scenario S --seeds A-B --jobs J --out ROOT/NAME --resume`:
an interrupted set keeps its finished runs, and running it again finishes it. The variant scenarios
are written to ROOT/scenarios/ (a shipped scenario plus the overrides below, paths made absolute), so
each campaign can be rerun alone with the command printed for it.

`same` compares two sets of the same campaigns seed for seed (e.g. `run regression` by two builds,
`--sim` naming the other one): the same when landed, unsafe and aborts agree and the touchdown
distances are within --tolerance-m; a different touchdown time or order of states is printed but
does not count. Exit 1 when a run differs or is missing.

`report` reads the campaigns in the folders given (DIR/summary.json, or DIR/*/summary.json) and
their runs' outcome.json files, or DIR/outcomes.jsonl (deckland_sim --collect; with --seeds, only
those seeds) and prints markdown tables
(per campaign: landed, unsafe, aborts, time to land, touchdown distance, |relative vertical velocity|
and deck tilt percentiles, and how the runs that did not land ended); with --figures it also writes
histograms of the touchdown figures and, for the sea set, success against heave.

Needs Debian's python3 (yaml, numpy, matplotlib).
"""
import argparse
import copy
import glob
import json
import os
import re
import subprocess
import sys

import yaml

from campaign_outcomes import has_runs, load_campaign

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
SCENARIOS = os.path.join(SOURCE, "config", "scenarios")
# The calm window's J, for keys a landing config leaves out (libdeckland's CalmWindowParams defaults).
CALM_DEFAULTS = {"speed_scale_mps": 0.2, "tilt_scale_rad": 0.025, "max_cost": 1.0}

# Sea-state sweep: heave peak to peak (m) and roll = pitch amplitude (deg), 10 deg at 1.5 m. The deck
# is raised with the heave so that its lowest point stays 0.25 m above the water plane.
# Beyond the 0.25-1.5 m range, 2 m and 3 m (roll and pitch held at 10 deg) look for where it fails.
SEA = [(h, round(10.0 * min(h, 1.5) / 1.5, 2)) for h in (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0)]

# Each fault alone, on paper.yaml. On the paper's sea and mission, compensation runs from
# about 20.3 s to 22.7 s and the final descent (state landing) from 22.7 s to touchdown at 27 s.
FAULTS = {
    "spikes_5pct": {"rangefinder": {"spike_prob": 0.05}},
    "zero_readings_5pct": {"rangefinder": {"dropout_prob": 0.05, "no_echo": "zero"}},
    "max_readings_5pct": {"rangefinder": {"dropout_prob": 0.05, "no_echo": "max"}},
    "range_dropouts_1s": {"faults": {"range_dropouts_s": [[18.0, 19.0], [21.0, 22.0], [24.0, 25.0]]}},
    "camera_drops_20pct": {"faults": {"camera_drop_prob": 0.2}},
    "occlusion_2s_compensation": {"faults": {"occlusions_s": [[20.5, 22.5]]}},
    "latency_150ms": {"faults": {"latency_s": 0.15}},
    "gusts_3mps": {"faults": {"gust_mps": 3.0}},
    # The mission flies to the announced position (not to fixed map coordinates next to the true
    # pad), so that inspection must find the pad.
    "pad_5m_off": {"vessel": {"pad_offset_m": [3.0, 4.0]},
                   "mission": os.path.join(SOURCE, "config", "land_announced.mission")},
}
FAULTS["all_together"] = {
    "rangefinder": {"spike_prob": 0.05, "dropout_prob": 0.05},
    "faults": {"range_dropouts_s": [[24.0, 25.0]], "camera_drop_prob": 0.2, "occlusions_s": [[20.5, 22.5]],
               "latency_s": 0.15, "gust_mps": 3.0},
    "vessel": {"pad_offset_m": [3.0, 4.0]},
    "mission": os.path.join(SOURCE, "config", "land_announced.mission"),
}

# Side-by-side comparisons: (name suffix, perception overrides, landing overrides).
METHODS = [
    ("joint_pi", None, None),
    ("area_pi", {"estimator": {"method": "area_weighted"}}, None),
    ("joint_pbvs", None, {"landing": {"horizontal_law": "pbvs"}}),
    ("area_pbvs", {"estimator": {"method": "area_weighted"}}, {"landing": {"horizontal_law": "pbvs"}}),
]


# pad_motion.search compared: (name suffix, landing overrides).
SEARCH = [
    ("predicted", {"pad_motion": {"search": "predicted"}}),
    ("last_seen", {"pad_motion": {"search": "last_seen"}}),
]


def merge(base, over):
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def load_scenario(name):
    path = os.path.join(SCENARIOS, name + ".yaml")
    with open(path) as f:
        sc = yaml.safe_load(f) or {}
    for key in ("pad", "camera", "mission"):  # absolute, so that the variant can live anywhere
        if key in sc:
            sc[key] = os.path.normpath(os.path.join(SCENARIOS, sc[key]))
    return sc


def write_yaml(path, data, header):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("# " + header + "\n")
        yaml.safe_dump(data, f, default_flow_style=None, sort_keys=False)
    return path


# Variants end at this simulated time: a landing takes about 27 s; runs that never land would
# otherwise fly the shipped scenarios' 240 s.
VARIANT_TIME_LIMIT_S = 120


def campaigns(kind, root):
    """[(name, scenario path, extra deckland_sim args)] of a set; writes the variant files."""
    out = []
    if kind == "scenarios":
        for path in sorted(glob.glob(os.path.join(SCENARIOS, "*.yaml"))):
            out.append((os.path.splitext(os.path.basename(path))[0], path, []))
    elif kind == "sea":
        base = merge(load_scenario("paper"), {"time_limit_s": VARIANT_TIME_LIMIT_S})
        for h, amp in SEA:
            sc = merge(base, {"sea": {"heave_peak_to_peak_m": h, "roll_amplitude_deg": amp,
                                      "pitch_amplitude_deg": amp},
                              "vessel": {"deck_height_m": max(0.5, 0.25 + h / 2)}})
            name = "sea_h%.2f" % h
            out.append((name, write_yaml(os.path.join(root, "scenarios", name + ".yaml"), sc,
                                         "sea sweep: paper.yaml with %.2f m peak to peak, %.2f deg" % (h, amp)), []))
    elif kind == "faults":
        base = merge(load_scenario("paper"), {"time_limit_s": VARIANT_TIME_LIMIT_S})
        for name, over in FAULTS.items():
            out.append(("fault_" + name, write_yaml(os.path.join(root, "scenarios", "fault_" + name + ".yaml"),
                                                    merge(base, over), "fault sweep: paper.yaml + " + json.dumps(over)), []))
    elif kind == "compare":
        for scen in ("paper", "rough"):
            for suffix, perc, land in METHODS:
                args = []
                if perc:
                    args += ["--perception-config", write_config(root, "perception_" + suffix, "perception.yaml", perc)]
                if land:
                    args += ["--landing-config", write_config(root, "landing_" + suffix, "landing.yaml", land)]
                out.append(("%s_%s" % (scen, suffix), os.path.join(SCENARIOS, scen + ".yaml"), args))
    elif kind == "search":
        for scen in ("lost_pad", "turning"):
            for suffix, land in SEARCH:
                args = ["--landing-config", write_config(root, "landing_search_" + suffix, "landing.yaml", land)]
                out.append(("%s_%s" % (scen, suffix), os.path.join(SCENARIOS, scen + ".yaml"), args))
    elif kind == "regression":
        for name in REGRESSION:
            out.append((name, os.path.join(SCENARIOS, name + ".yaml"), []))
    elif kind == "timing":
        paper_law = os.path.join(SOURCE, "config", "landing_paper.yaml")
        for path in sorted(glob.glob(os.path.join(SCENARIOS, "*.yaml"))):
            name = os.path.splitext(os.path.basename(path))[0]
            out.append((name + "_calm_window", path, []))
            out.append((name + "_paper_law", path, ["--landing-config", paper_law]))
    else:
        raise SystemExit("unknown set %r (%s)" % (kind, ", ".join(SETS)))
    return out


# The scenarios whose flights a change that must not alter behaviour is checked on (`same`).
REGRESSION = ("paper", "rough", "faults")
SETS = ("scenarios", "sea", "faults", "compare", "search", "timing", "regression")


def write_config(root, name, shipped, over):
    with open(os.path.join(SOURCE, "config", shipped)) as f:
        cfg = yaml.safe_load(f)
    return write_yaml(os.path.join(root, "configs", name + ".yaml"), merge(cfg, over),
                      "config/%s + %s" % (shipped, json.dumps(over)))


def cmd_run(a):
    root = os.path.abspath(a.out)
    todo = campaigns(a.set, root)
    if a.only:
        keep = set(a.only.split(","))
        todo = [c for c in todo if c[0] in keep]
    for name, scenario, extra in todo:
        cmd = [a.sim, "--scenario", scenario, "--seeds", a.seeds, "--jobs", str(a.jobs),
               "--out", os.path.join(root, name), "--resume"] + extra
        print("$ " + " ".join(cmd), flush=True)
        r = subprocess.run(cmd)
        if r.returncode == 1:  # runs whose process failed: listed in summary.json (failed_seeds)
            print("%s: some runs failed, see %s/summary.json" % (name, os.path.join(root, name)), file=sys.stderr)
        elif r.returncode != 0:
            raise SystemExit("%s: deckland_sim refused its input (exit code %d)" % (name, r.returncode))


def pct(values, q):
    import numpy as np
    return float(np.percentile(values, q)) if values else float("nan")


def not_landed_summary(runs):
    """How the runs that did not land ended: counts by end reason, final state and height band."""
    kinds = {}
    for o in runs:
        if o["landed"]:
            continue
        h = o.get("final_height_above_deck_m")
        band = "" if h is None else (", >= 1 m above the deck" if h >= 1.0 else ", < 1 m above the deck")
        key = "%s in %s%s" % (o["end_reason"], o.get("final_state", "?"), band)
        kinds[key] = kinds.get(key, 0) + 1
    return "; ".join("%d %s" % (n, k) for k, n in sorted(kinds.items(), key=lambda kv: -kv[1])) or "-"


def row(name, runs, mm=False):
    return _row(name, runs, mm).replace("nan", "–")


def _row(name, runs, mm=False):
    landed = [o for o in runs if o["landed"]]
    err = [o["touchdown_error_m"] * (1000 if mm else 100) for o in landed]
    vz = [abs(o["touchdown_rel_vz_mps"]) for o in landed]
    tilt = [o["touchdown_deck_tilt_deg"] for o in landed]
    ttl = [o["time_to_land_s"] for o in landed]
    n = len(runs)
    d = "%.2f" if mm else "%.1f"  # the distance's figures
    return (("| %s | %d | %d (%.1f %%) | %d | %d | %.1f / %.1f | " + " / ".join([d] * 3) +
             " | %.2f / %.2f / %.2f | %.1f / %.1f | %s |")
            % (name, n, len(landed), 100.0 * len(landed) / max(n, 1), sum(o["unsafe"] for o in runs),
               sum(o["aborts"] for o in runs), pct(ttl, 50), pct(ttl, 95), pct(err, 50), pct(err, 95),
               max(err) if err else float("nan"), pct(vz, 50), pct(vz, 95), max(vz) if vz else float("nan"),
               pct(tilt, 50), pct(tilt, 95), not_landed_summary(runs)))


def header(mm=False):
    return ("| campaign | runs | landed | unsafe | aborts | time to land p50 / p95 [s] | touchdown distance p50 / p95 / max [%s] "
            "| \\|rel vz\\| p50 / p95 / max [m/s] | deck tilt p50 / p95 [deg] | runs that did not land |\n"
            "|---|---|---|---|---|---|---|---|---|---|" % ("mm" if mm else "cm"))


CUT_ERROR = re.compile(r"motor cut: .*?error ([0-9.eE+-]+) m")


def cut_error_row(name, runs):
    """The error the motor cut was decided on (its transition's "error X m") against the true
    touchdown distance of the same run: how far the state machine's estimate was off at the cut."""
    diff, true = [], []
    for o in runs:
        cut = [m for m in (CUT_ERROR.search(t) for t in o.get("transitions", [])) if m]
        if not cut or o.get("touchdown_error_m") is None:
            continue
        estimated = float(cut[-1].group(1))
        diff.append(abs(o["touchdown_error_m"] - estimated))
        true.append(o["touchdown_error_m"])
    line = "| %s | %d | %.3f / %.3f / %.3f | %.3f / %.3f / %.3f |" % (
        name, len(diff), pct(diff, 50), pct(diff, 95), max(diff) if diff else float("nan"),
        pct(true, 50), pct(true, 95), max(true) if true else float("nan"))
    return line.replace("nan", "–")


def cut_delay_row(name, runs):
    """The time from the first contact with the deck (touchdown_time_s) to the motor cut, over the
    runs cut in the attempt that made that contact (no abort after it): how long the vehicle sits
    on the deck with its motors running while the cut is confirmed (touchdown.press_speed_mps)."""
    delays = []
    for o in runs:
        contact = o.get("touchdown_time_s")
        cut = first_stamp(o, "motor cut")
        if contact is None or cut is None:
            continue
        if any(": abort " in t and float(t.split(" s:", 1)[0]) > contact
               for t in o.get("transitions", [])):
            continue
        delays.append(cut - contact)
    line = "| %s | %d | %.2f / %.2f / %.2f |" % (
        name, len(delays), pct(delays, 50), pct(delays, 95), max(delays) if delays else float("nan"))
    return line.replace("nan", "–")


ABORT = re.compile(r"^[0-9.]+ s: (\w+) -> \w+: abort \d+: (.*)$")


def abort_reasons(runs):
    """The aborts of a campaign by the state they left and their reason (figures replaced by #, so
    that "pad lost in compensation for over 2.5 s" counts as one reason), most frequent first: a
    designed response (the climb after a scenario's occlusion) and a failure read apart."""
    counts = {}
    for o in runs:
        for t in o.get("transitions", []):
            m = ABORT.match(t)
            if not m:
                continue
            reason = re.sub(r"[0-9]+(\.[0-9]+)?", "#", m.group(2).split("; gave up")[0])
            key = "in %s: %s%s" % (m.group(1), reason, " (gave up)" if "; gave up" in m.group(2) else "")
            counts[key] = counts.get(key, 0) + 1
    return sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))


def aborts_row(name, runs):
    reasons = abort_reasons(runs)
    return "| %s | %d | %d | %s |" % (name, sum(o["aborts"] for o in runs),
                                      len([o for o in runs if o["aborts"]]),
                                      "; ".join("%d %s" % (n, k) for k, n in reasons) or "-")


def paired_row(name, runs, base):
    """Seed for seed against the first campaign given (`base`), over the seeds landed in both:
    how many touched down more level and less level, slower and faster (|rel vz|), the mean
    changes, and the runs with more and with fewer aborts (over the seeds in both)."""
    by_seed = {o["seed"]: o for o in base}
    pairs = [(by_seed[o["seed"]], o) for o in runs if o["seed"] in by_seed]
    landed = [(b, o) for b, o in pairs if b["landed"] and o["landed"]]
    dt = [o["touchdown_deck_tilt_deg"] - b["touchdown_deck_tilt_deg"] for b, o in landed]
    dv = [abs(o["touchdown_rel_vz_mps"]) - abs(b["touchdown_rel_vz_mps"]) for b, o in landed]
    mean = lambda v: sum(v) / len(v) if v else float("nan")
    return ("| %s | %d | %d / %d | %+.3f | %d / %d | %+.4f | %d / %d |"
            % (name, len(landed), sum(x < 0 for x in dt), sum(x > 0 for x in dt), mean(dt),
               sum(x < 0 for x in dv), sum(x > 0 for x in dv), mean(dv),
               sum(o["aborts"] > b["aborts"] for b, o in pairs),
               sum(o["aborts"] < b["aborts"] for b, o in pairs))).replace("nan", "–")


def calm_row(name, runs):
    """The calm window's figures: the touchdown's |rel vz| and deck tilt to three
    figures, the runs whose calm window fell back or took the best reachable time after its wait,
    and the time spent in landing (the wait)."""
    landed = [o for o in runs if o["landed"]]
    vz = [abs(o["touchdown_rel_vz_mps"]) for o in landed]
    tilt = [o["touchdown_deck_tilt_deg"] for o in landed]
    wait = [o.get("states", {}).get("landing", 0.0) for o in runs]
    has = lambda o, text: any(text in t for t in o.get("transitions", []))
    # A campaign that never planned a calm window (the paper's law) has no fall-backs to count: "–".
    count = (lambda text: str(len([o for o in runs if has(o, text)]))) \
        if any(has(o, "calm window") for o in runs) else (lambda text: "–")
    return ("| %s | %d | %d | %d | %.3f / %.3f / %.3f | %.2f / %.2f / %.2f | %s | %s | %.1f / %.1f |"
            % (name, len(runs), len(landed), sum(o["unsafe"] for o in runs), pct(vz, 50), pct(vz, 95),
               max(vz) if vz else float("nan"), pct(tilt, 50), pct(tilt, 95),
               max(tilt) if tilt else float("nan"), count("calm window: fall-back"),
               count("the best reachable taken"), pct(wait, 50), pct(wait, 95))
            ).replace("nan", "–")


def approach_cost(o):
    """The J of the last calm-window final approach of a run ("calm window: final approach for a
    touchdown at 31.2 s (J 0.42, heave and tilt)"), or None (no plan: the paper's law, or the
    fall-back)."""
    j = None
    for t in o.get("transitions", []):
        m = re.search(r"calm window: final approach for a touchdown at .*\(J ([0-9.]+(?:e[+-]?[0-9]+)?)", t)
        if m:
            j = float(m.group(1))
    return j


def cost_row(name, runs, limit):
    """The landed runs' deck tilt at touchdown split by the J of the approach flown: at most
    limit (a planned quiet window), above it (the best reachable after the wait), and no plan."""
    landed = [o for o in runs if o["landed"]]
    groups = [[o for o in landed if approach_cost(o) is not None and approach_cost(o) <= limit],
              [o for o in landed if approach_cost(o) is not None and approach_cost(o) > limit],
              [o for o in landed if approach_cost(o) is None]]
    cells = []
    for g in groups:
        tilt = [o["touchdown_deck_tilt_deg"] for o in g]
        cells.append("%d | %.2f / %.2f" % (len(g), pct(tilt, 50), pct(tilt, 95)))
    return ("| %s | %s |" % (name, " | ".join(cells))).replace("nan", "–")


def first_stamp(o, text):
    """The time of a run's first transition containing text ("20.00 s: ..."), or None."""
    for t in o.get("transitions", []):
        if text in t:
            return float(t.split(" s:", 1)[0])
    return None


def true_calm_share(run_dir, until_s, cw):
    """The share of a run's time in landing before until_s when the true deck (trajectory.csv:
    deck_z_m, deck_roll_deg, deck_pitch_deg) was quiet enough for the calm window: its J =
    (deck vz / speed_scale_mps)^2 + (roll^2 + pitch^2) / tilt_scale_rad^2 at most max_cost. None
    without a trajectory or such time."""
    import csv
    import math
    path = os.path.join(run_dir, "trajectory.csv")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        rows = [(float(r["t_s"]), float(r["deck_z_m"]), math.radians(float(r["deck_roll_deg"])),
                 math.radians(float(r["deck_pitch_deg"])), r["state"]) for r in csv.DictReader(f)]
    quiet = total = 0
    for (t0, z0, _, _, _), (t, z, roll, pitch, state) in zip(rows, rows[1:]):
        if state != "landing" or t >= until_s or t <= t0:
            continue
        j = ((z - z0) / (t - t0) / cw["speed_scale_mps"]) ** 2 + (roll ** 2 + pitch ** 2) / cw["tilt_scale_rad"] ** 2
        total += 1
        quiet += j <= cw["max_cost"]
    return quiet / total if total else None


def windows_row(name, runs, cw):
    """The landed runs of a calm-window campaign split into those that planned a window (J <=
    max_cost) and those that waited it out and took the best reachable time: how many, their deck
    tilt at touchdown, and the mean share of their wait (in landing, until the plan or the wait's
    end) when the true deck was quiet enough (true_calm_share). Quiet moments in a wait that ran
    out were there but not predicted so."""
    planned, waited_out = [], []
    for o in runs:
        if not o["landed"]:
            continue
        waited_s = first_stamp(o, "the best reachable taken")
        planned_s = first_stamp(o, "calm window: final approach for")
        if waited_s is not None:
            waited_out.append((o, true_calm_share(o["_dir"], waited_s, cw)))
        elif planned_s is not None:
            planned.append((o, true_calm_share(o["_dir"], planned_s, cw)))
    cells = []
    for group in (planned, waited_out):
        tilt = [o["touchdown_deck_tilt_deg"] for o, _ in group]
        shares = [share for _, share in group if share is not None]
        cells.append("%d | %.2f / %.2f | %s" % (len(group), pct(tilt, 50), pct(tilt, 95),
                                                "%.0f %%" % (100.0 * sum(shares) / len(shares)) if shares else "–"))
    return ("| %s | %s |" % (name, " | ".join(cells))).replace("nan", "–")


def campaign_dirs(paths):
    """Campaign folders (DIR/summary.json) among paths, or one level under them."""
    out = []
    for p in paths:
        p = os.path.abspath(p)
        if os.path.isfile(os.path.join(p, "summary.json")):
            out.append(p)
        else:
            out += sorted(d for d in glob.glob(os.path.join(p, "*")) if os.path.isfile(os.path.join(d, "summary.json")))
    return out


def campaign_names(dirs):
    """A row name for each campaign folder: its name, or, where two share it (variants of one
    scenario: camp/D/faults, camp/W/faults), its parent's name too ("D/faults")."""
    base = [os.path.basename(d) for d in dirs]
    return [os.path.join(os.path.basename(os.path.dirname(d)), b) if base.count(b) > 1 else b
            for d, b in zip(dirs, base)]


def cmd_report(a):
    def table(head, row_of):
        """A further table: its header, then a row of each campaign."""
        print()
        print(head)
        for name, runs in data.items():
            print(row_of(name, runs))

    dirs = campaign_dirs(a.paths)
    if not dirs:
        raise SystemExit("no campaign (DIR/summary.json) in " + " ".join(a.paths))
    lo, hi = (int(x) for x in a.seeds.split("-")) if a.seeds else (0, 1 << 62)
    names = campaign_names(dirs)
    data = {}
    for d, name in zip(dirs, names):
        data[name] = [o for o in load_campaign(d) if lo <= o["seed"] <= hi]
    print(header(a.mm))
    for name, runs in data.items():
        print(row(name, runs, a.mm))
    for d, name in zip(dirs, names):
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        print("<!-- %s: %s; outcomes of seeds %s; campaign real-time factor %.1f -->"
              % (name, s["scenario"], a.seeds or "%s-%s" % (s["seeds"]["first"], s["seeds"]["last"]),
                 s.get("real_time_factor", 0)))
    if a.cut_error:
        table("| campaign | cuts | \\|true - estimated\\| error at the cut p50 / p95 / max [m] "
              "| true touchdown distance p50 / p95 / max [m] |\n|---|---|---|---|",
              cut_error_row)
    if a.cut_delay:
        table("| campaign | runs cut in the attempt of their first contact "
              "| first contact to the motor cut p50 / p95 / max [s] |\n|---|---|---|",
              cut_delay_row)
    if a.aborts:
        table("| campaign | aborts | runs with an abort | aborts by state left and reason |\n|---|---|---|---|",
              aborts_row)
    if a.by_cost is not None:
        table("| campaign | runs J <= %g | deck tilt p50 / p95 [deg] | runs J > %g | deck tilt p50 / p95 [deg] "
              "| runs without a plan | deck tilt p50 / p95 [deg] |\n|---|---|---|---|---|---|---|"
              % (a.by_cost, a.by_cost),
              lambda name, runs: cost_row(name, runs, a.by_cost))
    if a.windows:
        try:
            with open(a.landing_config) as f:
                doc = yaml.safe_load(f) or {}
            cw = dict(CALM_DEFAULTS, **(doc.get("calm_window") or {}))
            for k in CALM_DEFAULTS:
                cw[k] = float(cw[k])
        except (OSError, yaml.YAMLError, AttributeError, TypeError, ValueError) as e:
            raise SystemExit("--landing-config %s: not a landing config with calm_window.%s: %s"
                             % (a.landing_config, "/".join(CALM_DEFAULTS), e))
        table("| campaign | runs that planned a window | deck tilt p50 / p95 [deg] | true deck quiet in their wait "
              "| runs that waited it out | deck tilt p50 / p95 [deg] | true deck quiet in their wait |\n"
              "|---|---|---|---|---|---|---|",
              lambda name, runs: windows_row(name, runs, cw))
        print("<!-- quiet: J = (deck vz / %g m/s)^2 + tilt^2 / (%g rad)^2 <= %g (%s) -->"
              % (cw["speed_scale_mps"], cw["tilt_scale_rad"], cw["max_cost"], a.landing_config))
    if a.calm:
        table("| campaign | runs | landed | unsafe | \\|rel vz\\| p50 / p95 / max [m/s] "
              "| deck tilt p50 / p95 / max [deg] | calm window fell back | best reachable taken "
              "| time in landing p50 / p95 [s] |\n|---|---|---|---|---|---|---|---|---|",
              calm_row)
    if a.paired:
        base_name = next(iter(data))
        table("| campaign, seed for seed against %s | runs landed in both | deck tilt lower / higher "
              "| mean tilt change [deg] | \\|rel vz\\| lower / higher | mean \\|rel vz\\| change [m/s] "
              "| runs with more / fewer aborts |\n|---|---|---|---|---|---|---|" % base_name,
              lambda name, runs: paired_row(name, runs, data[base_name]))
    if a.figures:
        figures(a.figures, data)


def figures(out, data):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(out, exist_ok=True)
    prefix = os.path.basename(os.path.normpath(out))
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    for name, runs in data.items():
        landed = [o for o in runs if o["landed"]]
        if not landed:
            continue
        for ax, key, scale in ((axes[0], "touchdown_error_m", 100.0), (axes[1], "touchdown_rel_vz_mps", 1.0),
                               (axes[2], "touchdown_deck_tilt_deg", 1.0)):
            ax.hist([abs(o[key]) * scale for o in landed], bins=30, histtype="step", label=name)
    for ax, label in zip(axes, ("touchdown distance from the pad centre [cm]", "|relative vertical velocity| [m/s]",
                                "deck tilt at touchdown [deg]")):
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "touchdown_histograms.png"), dpi=110)
    plt.close(fig)
    sea = sorted((float(n.split("sea_h")[1]), runs) for n, runs in data.items() if n.startswith("sea_h"))
    if sea:
        fig, ax = plt.subplots(figsize=(6, 3.6))
        hs = [h for h, _ in sea]
        n = [max(len(r), 1) for _, r in sea]
        ax.plot(hs, [100.0 * sum(o["landed"] for o in r) / k for (_, r), k in zip(sea, n)], "o-", label="landed")
        ax.plot(hs, [100.0 * sum(o["unsafe"] for o in r) / k for (_, r), k in zip(sea, n)], "s-", label="unsafe")
        ax.plot(hs, [100.0 * sum((not o["landed"]) and not o["unsafe"] for o in r) / k for (_, r), k in zip(sea, n)],
                "^-", label="not landed, safe")
        ax.set_xlabel("peak-to-peak heave [m] (roll = pitch amplitude: 10 deg x heave / 1.5 m)")
        ax.set_ylabel("% of runs")
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "success_vs_heave.png"), dpi=110)
        plt.close(fig)
    print("figures in %s (%s)" % (out, prefix), file=sys.stderr)


def campaigns_in(root):
    """{name: folder} of the campaigns in root: root itself when it holds runs, else its subfolders."""
    if has_runs(root):
        return {os.path.basename(os.path.normpath(root)): root}
    return {os.path.basename(d): d for d in sorted(glob.glob(os.path.join(root, "*"))) if has_runs(d)}


def state_path(o):
    """The states a run went through, in order (from its transitions, without the reasons)."""
    path = []
    for t in o.get("transitions", []):
        m = re.match(r"\s*[-0-9.]+ s: (\w+) -> (\w+)", t)
        if m and m.group(1) != m.group(2):
            path.append(m.group(2))
    return path


def compare_runs(a, b, tolerance_m):
    """What differs between two outcomes of one seed that `same` counts: landed, unsafe, aborts,
    the touchdown distance beyond tolerance_m. Returns (differences, notes): notes are
    differences that do not count (the touchdown time, the states' order)."""
    diffs, notes = [], []
    for key in ("landed", "unsafe", "aborts"):
        if a.get(key) != b.get(key):
            diffs.append("%s %s -> %s" % (key, a.get(key), b.get(key)))
    ea, eb = a.get("touchdown_error_m"), b.get("touchdown_error_m")
    if ea is not None and eb is not None and abs(ea - eb) > tolerance_m:
        diffs.append("touchdown distance %.3f -> %.3f m" % (ea, eb))
    ta, tb = a.get("time_to_land_s"), b.get("time_to_land_s")
    if ta is not None and tb is not None and abs(ta - tb) > 0.05:
        notes.append("time to land %.2f -> %.2f s" % (ta, tb))
    if state_path(a) != state_path(b):
        notes.append("states %s -> %s" % (" ".join(state_path(a)), " ".join(state_path(b))))
    return diffs, notes


def cmd_same(a):
    before, after = campaigns_in(a.before), campaigns_in(a.after)
    if not before:
        raise SystemExit("%s: no campaign (no seed_*/outcome.json)" % a.before)
    if len(before) == 1 and len(after) == 1 and glob.glob(os.path.join(a.after, "seed_*")):
        after = {next(iter(before)): next(iter(after.values()))}  # two campaign folders: each other's
    differing, compared, missing = 0, 0, []
    for name, d in before.items():
        if name not in after:
            missing.append(name)
            continue
        runs_b = {o["seed"]: o for o in load_campaign(d)}
        runs_a = {o["seed"]: o for o in load_campaign(after[name])}
        for seed in sorted(runs_b):
            if seed not in runs_a:
                missing.append("%s seed %d" % (name, seed))
                continue
            compared += 1
            diffs, notes = compare_runs(runs_b[seed], runs_a[seed], a.tolerance_m)
            if diffs:
                differing += 1
                print("%s seed %d: DIFFERENT: %s" % (name, seed, "; ".join(diffs + notes)))
            elif notes:
                print("%s seed %d: same (%s)" % (name, seed, "; ".join(notes)))
    for m in missing:
        print("%s: missing from %s" % (m, a.after))
    print("%d runs compared, %d different, %d missing (landed, unsafe, aborts, touchdown within %.3f m)"
          % (compared, differing, len(missing), a.tolerance_m))
    if differing or missing or not compared:
        raise SystemExit(1)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("set", choices=SETS)
    r.add_argument("--out", required=True)
    r.add_argument("--seeds", default="1-200")
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--sim", default=os.path.join(SOURCE, "build", "bin", "deckland_sim"))
    r.add_argument("--only", help="comma-separated campaign names of the set")
    r.set_defaults(func=cmd_run)
    q = sub.add_parser("report")
    q.add_argument("paths", nargs="+", help="campaign folders, or folders holding them")
    q.add_argument("--seeds", help="only the runs of seeds A-B (the same seeds for every campaign)")
    q.add_argument("--figures", help="folder for the plots")
    q.add_argument("--cut-error", action="store_true",
                   help="also a table of the motor cut's estimated error against the true touchdown distance")
    q.add_argument("--calm", action="store_true",
                   help="also a table of the calm window's figures: |rel vz| and tilt to three "
                        "figures, fall-backs, best reachable taken, time in landing")
    q.add_argument("--by-cost", type=float, nargs="?", const=1.0, metavar="LIMIT",
                   help="also a table of the landed runs' deck tilt split by the J of the calm-window "
                        "approach flown: at most LIMIT (default 1, calm_window.max_cost), above, none")
    q.add_argument("--windows", action="store_true",
                   help="also a table of the landed runs that planned a calm window and of those that "
                        "waited it out (the best reachable taken): their tilt, and the share of their "
                        "wait when the true deck (trajectory.csv) was quiet enough, J <= max_cost")
    q.add_argument("--landing-config", default=os.path.join(SOURCE, "config", "landing.yaml"),
                   help="for --windows: the landing config whose calm_window scales and max_cost define "
                        "J (default: the shipped config/landing.yaml)")
    q.add_argument("--cut-delay", action="store_true",
                   help="also a table of the time from the first contact to the motor cut")
    q.add_argument("--aborts", action="store_true",
                   help="also a table of the aborts by the state they left and their reason")
    q.add_argument("--paired", action="store_true",
                   help="also a table of each campaign against the first given, seed for seed: runs "
                        "more and less level, slower and faster at touchdown, the mean changes, runs "
                        "with more and fewer aborts")
    q.add_argument("--mm", action="store_true",
                   help="touchdown distance in mm, two decimals (for landings millimetres apart)")
    q.set_defaults(func=cmd_report)
    m = sub.add_parser("same", help="are two builds' flights the same? (exit 1 when not)")
    m.add_argument("before", help="a campaign folder, or a folder of campaigns (e.g. a `run regression` ROOT)")
    m.add_argument("after", help="the same campaigns flown by the other build")
    m.add_argument("--tolerance-m", type=float, default=0.01,
                   help="largest touchdown-distance difference that counts as the same (default 0.01 m)")
    m.set_defaults(func=cmd_same)
    a = p.parse_args()
    a.func(a)


if __name__ == "__main__":
    main()
