#!/usr/bin/python3
"""Holds the outputs of deckland's programs to their command contracts (docs/architecture.md).

  check_contracts.py estimate FILE         deckland_estimate's output: one JSON object a line
  check_contracts.py outcome PATH          deckland_sim's outcome.json; PATH is the file, or a folder
                                           searched for outcome.json files (at least one)
  check_contracts.py summary FILE [DIR]    a campaign's summary.json; when the campaign's folder DIR
                                           (default: the folder of FILE) holds outcomes of its seeds,
                                           the summary's figures must agree with them

Prints each problem found, as `path: problem`, and exits 1 if there is any (2 on a bad command
line); exits 0 silently otherwise. Standard library only.
"""

import json
import math
import os
import re
import sys

STATE_NAMES = ("initialization", "inspection", "holding", "descending", "ascending",
               "compensation", "landing")
TOUCHDOWN_FIELDS = ("touchdown_error_m", "touchdown_rel_vz_mps", "touchdown_deck_tilt_deg",
                    "time_to_land_s")
ESTIMATE_METHODS = ("joint", "area_weighted")
STATS_KEYS = ("count", "median", "p95", "mean", "max")


class Checker:
    def __init__(self):
        self.problems = []

    def problem(self, where, text):
        self.problems.append(f"{where}: {text}")

    # --- types (JSON booleans are not numbers here, although Python's bool is an int) ---------
    @staticmethod
    def is_number(v):
        return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)

    @staticmethod
    def is_int(v):
        return isinstance(v, int) and not isinstance(v, bool)

    def field(self, where, obj, key, kinds, nullable=False):
        """Checks that obj[key] exists and is of the kind: 'bool', 'number', 'int', 'string',
        'array', 'object'. Returns (present, value)."""
        if key not in obj:
            self.problem(where, f"missing field `{key}`")
            return False, None
        v = obj[key]
        if v is None:
            if not nullable:
                self.problem(where, f"`{key}` is null")
            return True, None
        ok = {
            "bool": isinstance(v, bool),
            "number": self.is_number(v),
            "int": self.is_int(v),
            "string": isinstance(v, str),
            "array": isinstance(v, list),
            "object": isinstance(v, dict),
        }[kinds]
        if not ok:
            self.problem(where, f"`{key}` should be {'a' if kinds != 'int' else 'an'} {kinds}"
                                f"{' or null' if nullable else ''}, not {json.dumps(v)[:60]}")
            return True, None
        return True, v

    def load_json(self, path):
        try:
            with open(path, encoding="utf-8") as f:
                return json.load(f)
        except (OSError, ValueError) as e:
            self.problem(path, f"cannot read JSON: {e}")
            return None

    # --- deckland_estimate ----------------------------------------------------------------------
    def estimate(self, path):
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.read().splitlines()
        except OSError as e:
            self.problem(path, f"cannot read: {e}")
            return
        if not any(line.strip() for line in lines):
            self.problem(path, "no JSON line")
        for n, line in enumerate(lines, 1):
            where = f"{path}:{n}"
            if not line.strip():
                self.problem(where, "empty line")
                continue
            try:
                obj = json.loads(line)
            except ValueError as e:
                self.problem(where, f"not a JSON object: {e}")
                continue
            if not isinstance(obj, dict):
                self.problem(where, "not a JSON object")
                continue
            self.estimate_line(where, obj)

    def estimate_line(self, where, obj):
        self.field(where, obj, "image", "string")
        _, tags = self.field(where, obj, "tags", "array")
        if tags is not None and not all(self.is_int(t) for t in tags):
            self.problem(where, f"`tags` should hold integer ids, not {json.dumps(tags)[:60]}")
        _, method = self.field(where, obj, "method", "string")
        if method is not None and method not in ESTIMATE_METHODS:
            self.problem(where, f"`method` {method!r} is none of {', '.join(ESTIMATE_METHODS)}")
        present, pose = self.field(where, obj, "pose", "object", nullable=True)
        if pose is not None:
            for key, size in (("t", 3), ("q", 4)):
                v = pose.get(key)
                if not (isinstance(v, list) and len(v) == size and all(self.is_number(x) for x in v)):
                    self.problem(where, f"`pose.{key}` should be {size} numbers, not {json.dumps(v)}")
                    v = None
                if key == "q" and v is not None and abs(math.sqrt(sum(x * x for x in v)) - 1) > 1e-3:
                    self.problem(where, f"`pose.q` {v} is not a unit quaternion [w, x, y, z]")
            for key in pose:
                if key not in ("t", "q"):
                    self.problem(where, f"`pose` has an unknown field `{key}`")
        # Fields beyond the contract, checked when written.
        if "error" in obj:
            if not isinstance(obj["error"], str):
                self.problem(where, "`error` should be a string")
            if present and pose is not None:
                self.problem(where, "a line with an `error` has a pose")
        if "reliable" in obj:
            if not isinstance(obj["reliable"], bool):
                self.problem(where, "`reliable` should be a boolean")
            elif obj["reliable"] and pose is None:
                self.problem(where, "`reliable` is true without a pose")
        if "reprojection_error_px" in obj:
            _, err = self.field(where, obj, "reprojection_error_px", "number", nullable=True)
            if (obj["reprojection_error_px"] is None) != (pose is None) and present:
                self.problem(where, "`reprojection_error_px` should be null exactly when `pose` is")
            if err is not None and err < 0:
                self.problem(where, "`reprojection_error_px` is negative")
        if "tags_used" in obj:
            v = obj["tags_used"]
            if not (self.is_int(v) or (isinstance(v, list) and all(self.is_int(t) for t in v))):
                self.problem(where, "`tags_used` should be a count or a list of tag ids")

    # --- deckland_sim: one run's outcome.json -----------------------------------------------------
    def outcome(self, path):
        if os.path.isdir(path):
            found = []
            for root, dirs, files in os.walk(path):
                dirs.sort()
                if "outcome.json" in files:
                    found.append(os.path.join(root, "outcome.json"))
            if not found:
                self.problem(path, "no outcome.json in this folder or below it")
            for f in found:
                self.outcome_file(f)
        elif os.path.exists(path):
            self.outcome_file(path)
        else:
            self.problem(path, "no such file or folder")

    def outcome_file(self, path):
        o = self.load_json(path)
        if o is None:
            return None
        if not isinstance(o, dict):
            self.problem(path, "not a JSON object")
            return None
        _, landed = self.field(path, o, "landed", "bool")
        self.field(path, o, "unsafe", "bool")
        figures = {}
        for key in TOUCHDOWN_FIELDS:
            present, v = self.field(path, o, key, "number", nullable=True)
            if not present or (v is None and o[key] is not None):
                continue  # missing or of the wrong type: already reported
            figures[key] = v
            if landed is True and v is None:
                self.problem(path, f"`{key}` is null although the run landed")
            if landed is False and v is not None:
                self.problem(path, f"`{key}` is {v} although the run did not land (should be null)")
        for key in ("touchdown_error_m", "time_to_land_s"):
            if figures.get(key) is not None and figures[key] < 0:
                self.problem(path, f"`{key}` is negative")
        _, aborts = self.field(path, o, "aborts", "int")
        if aborts is not None and aborts < 0:
            self.problem(path, "`aborts` is negative")
        _, sim = self.field(path, o, "sim_time_s", "number")
        _, wall = self.field(path, o, "wall_time_s", "number")
        for key, v in (("sim_time_s", sim), ("wall_time_s", wall)):
            if v is not None and v < 0:
                self.problem(path, f"`{key}` is negative")
        _, states = self.field(path, o, "states", "object")
        if states is not None:
            for name in STATE_NAMES:
                if name not in states:
                    self.problem(path, f"`states` lacks the state `{name}`")
            total = 0.0
            for name, v in states.items():
                # Besides the seven, the mission's phases before the landing (takeoff, climb,
                # cruise...) may be timed too, under lower-case names.
                if name not in STATE_NAMES and not re.fullmatch(r"[a-z][a-z0-9_]*", name):
                    self.problem(path, f"`states` has `{name}`, not a lower-case state name (the "
                                       f"seven: {', '.join(STATE_NAMES)})")
                if not self.is_number(v) or v < 0:
                    self.problem(path, f"`states.{name}` should be seconds (a number >= 0), "
                                       f"not {json.dumps(v)}")
                else:
                    total += v
            if sim is not None and total > sim + 1e-6 * max(1.0, sim) + 0.05:
                self.problem(path, f"the time in the states ({total:.3f} s) exceeds "
                                   f"`sim_time_s` ({sim:.3f} s)")
        ttl = figures.get("time_to_land_s")
        if ttl is not None and sim is not None and ttl > sim + 1e-6:
            self.problem(path, f"`time_to_land_s` ({ttl}) exceeds `sim_time_s` ({sim})")
        # Fields beyond the contract, checked when written.
        if "real_time_factor" in o:
            _, rtf = self.field(path, o, "real_time_factor", "number")
            if rtf is not None and sim is not None and wall is not None:
                want = sim / wall if wall > 0 else 0.0
                if not close(rtf, want):
                    self.problem(path, f"`real_time_factor` {rtf} is not sim_time_s / wall_time_s "
                                       f"({want})")
        if "seed" in o:
            self.field(path, o, "seed", "int")
        if "cut_true_height_m" in o:
            present, v = self.field(path, o, "cut_true_height_m", "number", nullable=True)
            if present and landed is True and v is None:
                self.problem(path, "`cut_true_height_m` is null although the run landed (a cut)")
        if "first_contact" in o:
            _, c = self.field(path, o, "first_contact", "object")
            if c is not None:
                _, touched = self.field(path + " first_contact", c, "touched_deck", "bool")
                for key in ("error_m", "rel_vz_mps", "deck_tilt_deg"):
                    present, v = self.field(path + " first_contact", c, key, "number", nullable=True)
                    if present and touched is not None and (c[key] is None) == touched:
                        self.problem(path, f"`first_contact.{key}` should be null exactly when "
                                           f"the deck was not touched")
        if "autopilot_events" in o or "autopilot" in o:
            _, events = self.field(path, o, "autopilot_events", "array")
            for e in events or []:
                if not (isinstance(e, dict) and self.is_number(e.get("t_s"))
                        and isinstance(e.get("text"), str)):
                    self.problem(path, f"`autopilot_events` has {json.dumps(e)}, not "
                                       f"{{\"t_s\": seconds, \"text\": a string}}")
            _, a = self.field(path, o, "autopilot", "object")
            if a is not None:
                _, by = self.field(path + " autopilot", a, "motors_stopped_by", "string",
                                   nullable=True)
                if by not in (None, "disarm_command", "land_detector"):
                    self.problem(path, f"`autopilot.motors_stopped_by` is {json.dumps(by)}")
                self.field(path + " autopilot", a, "disarm_true_height_m", "number", nullable=True)
                for key in ("offboard_setpoints", "offboard_setpoints_ignored",
                            "offboard_setpoints_followed_outside_offboard"):
                    _, n = self.field(path + " autopilot", a, key, "int")
                    if n is not None and n < 0:
                        self.problem(path, f"`autopilot.{key}` is negative")
        return o

    # --- a campaign's summary.json ------------------------------------------------------------
    def summary(self, path, folder=None):
        s = self.load_json(path)
        if s is None:
            return
        if not isinstance(s, dict):
            self.problem(path, "not a JSON object")
            return
        ints = {}
        for key in ("runs", "landed", "unsafe_count", "aborts", "missing", "failed", "running"):
            required = key in ("runs", "landed", "unsafe_count")
            if required or key in s:
                _, v = self.field(path, s, key, "int")
                if v is not None and v < 0:
                    self.problem(path, f"`{key}` is negative")
                ints[key] = v
        _, rate = self.field(path, s, "success_rate", "number")
        runs, landed, unsafe = ints.get("runs"), ints.get("landed"), ints.get("unsafe_count")
        if rate is not None:
            if not 0 <= rate <= 1:
                self.problem(path, f"`success_rate` {rate} is not within [0, 1]")
            if runs is not None and landed is not None:
                want = landed / runs if runs > 0 else 0.0
                if not close(rate, want):
                    self.problem(path, f"`success_rate` {rate} is not landed / runs ({want})")
        if runs is not None:
            for key in ("landed", "unsafe_count"):
                if ints.get(key) is not None and ints[key] > runs:
                    self.problem(path, f"`{key}` ({ints[key]}) exceeds `runs` ({runs})")
        if "unsafe_seeds" in s:
            _, seeds = self.field(path, s, "unsafe_seeds", "array")
            if seeds is not None and unsafe is not None and len(seeds) != unsafe:
                self.problem(path, f"`unsafe_seeds` lists {len(seeds)} seeds, `unsafe_count` is "
                                   f"{unsafe}")
        if "failed_seeds" in s:
            _, seeds = self.field(path, s, "failed_seeds", "array")
            if seeds is not None and ints.get("failed") is not None and len(seeds) != ints["failed"]:
                self.problem(path, f"`failed_seeds` lists {len(seeds)} seeds, `failed` is "
                                   f"{ints['failed']}")
        first = last = None
        if "seeds" in s:
            _, seeds = self.field(path, s, "seeds", "object")
            if seeds is not None:
                _, first = self.field(path, seeds, "first", "int")
                _, last = self.field(path, seeds, "last", "int")
                if first is not None and last is not None:
                    if last < first:
                        self.problem(path, f"`seeds.last` ({last}) is before `seeds.first` ({first})")
                    elif None not in (runs, ints.get("missing"), ints.get("failed")) and \
                            runs + ints["missing"] + ints["failed"] + (ints.get("running") or 0) \
                            != last - first + 1:
                        self.problem(path, "runs + missing + failed + running is not the number of seeds")
        # Percentiles of the touchdown figures.
        stats = {}
        for key in ("touchdown_error_m", "abs_touchdown_rel_vz_mps", "touchdown_deck_tilt_deg",
                    "time_to_land_s"):
            _, st = self.field(path, s, key, "object")
            if st is not None:
                stats[key] = st
                self.stats(path, key, st, landed)
        _, sim = self.field(path, s, "sim_time_s", "number")
        _, wall = self.field(path, s, "wall_time_s", "number")
        _, rtf = self.field(path, s, "real_time_factor", "number")
        if None not in (sim, wall, rtf):
            want = sim / wall if wall > 0 else 0.0
            if not close(rtf, want):
                self.problem(path, f"`real_time_factor` {rtf} is not sim_time_s / wall_time_s ({want})")
        # Against the outcomes of the campaign's seeds.
        folder = folder if folder is not None else (os.path.dirname(path) or ".")
        if first is None or last is None or last < first:
            return
        outcomes = {}
        for seed in range(first, last + 1):
            f = os.path.join(folder, f"seed_{seed:06d}", "outcome.json")
            if os.path.exists(f):
                o = self.outcome_file(f)
                if o is not None:
                    outcomes[seed] = o
        if not outcomes:
            if folder != (os.path.dirname(path) or "."):
                self.problem(folder, f"no outcome of the seeds {first}-{last} in this folder")
            return
        self.summary_against(path, s, ints, stats, sim, wall, rtf, outcomes)

    def stats(self, path, key, st, landed):
        where = f"`{key}`"
        for k in STATS_KEYS:
            if k not in st:
                self.problem(path, f"{where} lacks `{k}`")
        count = st.get("count")
        if not self.is_int(count) or count < 0:
            self.problem(path, f"{where}.count should be an integer >= 0")
            return
        if landed is not None and count != landed:
            self.problem(path, f"{where}.count ({count}) is not the number of landings ({landed})")
        values = {}
        for k in ("median", "p95", "mean", "max"):
            v = st.get(k)
            if count == 0 and v is not None:
                self.problem(path, f"{where}.{k} should be null when nothing landed")
            elif count > 0 and not self.is_number(v):
                self.problem(path, f"{where}.{k} should be a number, not {json.dumps(v)}")
            elif count > 0:
                values[k] = v
        if len(values) == 4:
            eps = 1e-9 * max(1.0, abs(values["max"]))
            if not values["median"] <= values["p95"] + eps or not values["p95"] <= values["max"] + eps:
                self.problem(path, f"{where}: median <= p95 <= max does not hold ({values})")
            if values["mean"] > values["max"] + eps:
                self.problem(path, f"{where}: the mean exceeds the maximum")

    def summary_against(self, path, s, ints, stats, sim, wall, rtf, outcomes):
        def good(o, key, kind):
            return key in o and (isinstance(o[key], bool) if kind == "bool" else self.is_number(o[key]))
        runs = len(outcomes)
        landed = [o for o in outcomes.values() if good(o, "landed", "bool") and o["landed"]]
        unsafe = [seed for seed, o in outcomes.items() if good(o, "unsafe", "bool") and o["unsafe"]]
        expect = {"runs": runs, "landed": len(landed), "unsafe_count": len(unsafe)}
        if "aborts" in ints:
            expect["aborts"] = sum(o["aborts"] for o in outcomes.values()
                                   if self.is_int(o.get("aborts")))
        for key, want in expect.items():
            if ints.get(key) is not None and ints[key] != want:
                self.problem(path, f"`{key}` is {ints[key]}, the outcomes give {want}")
        if "unsafe_seeds" in s and isinstance(s["unsafe_seeds"], list) and \
                sorted(s["unsafe_seeds"]) != sorted(unsafe):
            self.problem(path, f"`unsafe_seeds` {s['unsafe_seeds']} are not the unsafe outcomes' "
                               f"seeds {unsafe}")
        if s.get("success_rate") is not None and self.is_number(s["success_rate"]):
            want = len(landed) / runs
            if not close(s["success_rate"], want):
                self.problem(path, f"`success_rate` {s['success_rate']} is not the outcomes' {want}")
        sources = {"touchdown_error_m": ("touchdown_error_m", lambda x: x),
                   "abs_touchdown_rel_vz_mps": ("touchdown_rel_vz_mps", abs),
                   "touchdown_deck_tilt_deg": ("touchdown_deck_tilt_deg", lambda x: x),
                   "time_to_land_s": ("time_to_land_s", lambda x: x)}
        for key, st in stats.items():
            field, f = sources[key]
            values = [f(o[field]) for o in landed if good(o, field, "number")]
            want = figures(values)
            for k, v in want.items():
                got = st.get(k)
                if v is None or got is None:
                    if got != v:
                        self.problem(path, f"`{key}.{k}` is {got}, the outcomes give {v}")
                elif not self.is_number(got) or not close(got, v):
                    self.problem(path, f"`{key}.{k}` is {got}, the outcomes give {v}")
        total_sim = sum(o["sim_time_s"] for o in outcomes.values() if good(o, "sim_time_s", "number"))
        total_wall = sum(o["wall_time_s"] for o in outcomes.values() if good(o, "wall_time_s", "number"))
        if sim is not None and not close(sim, total_sim):
            self.problem(path, f"`sim_time_s` {sim} is not the outcomes' total {total_sim}")
        if wall is not None and not close(wall, total_wall):
            self.problem(path, f"`wall_time_s` {wall} is not the outcomes' total {total_wall}")
        if rtf is not None:
            want = total_sim / total_wall if total_wall > 0 else 0.0
            if not close(rtf, want):
                self.problem(path, f"`real_time_factor` {rtf} is not the outcomes' {want}")


def percentile(values, p):
    """Linear interpolation between order statistics (numpy's default)."""
    v = sorted(values)
    pos = p / 100.0 * (len(v) - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (pos - lo) * (v[hi] - v[lo])


def figures(values):
    if not values:
        return {"count": 0, "median": None, "p95": None, "mean": None, "max": None}
    return {"count": len(values), "median": percentile(values, 50), "p95": percentile(values, 95),
            "mean": sum(values) / len(values), "max": max(values)}


def close(a, b):
    return abs(a - b) <= 1e-6 * max(1.0, abs(a), abs(b))


def main(argv):
    usage = ("usage: check_contracts.py estimate FILE | outcome FILE_OR_FOLDER | "
             "summary FILE [FOLDER]")
    if len(argv) < 3 or argv[1] not in ("estimate", "outcome", "summary") or \
            (argv[1] != "summary" and len(argv) != 3) or len(argv) > 4:
        if len(argv) > 1 and argv[1] in ("-h", "--help"):
            print(__doc__.strip())
            return 0
        print(usage, file=sys.stderr)
        return 2
    c = Checker()
    if argv[1] == "estimate":
        c.estimate(argv[2])
    elif argv[1] == "outcome":
        c.outcome(argv[2])
    else:
        c.summary(argv[2], argv[3] if len(argv) == 4 else None)
    for p in c.problems:
        print(p)
    return 1 if c.problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
