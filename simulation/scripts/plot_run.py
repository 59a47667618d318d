#!/usr/bin/python3
"""plot_run.py DIR: the plots of one deckland_sim run (Debian's /usr/bin/python3 with matplotlib).

Reads DIR/trajectory.csv and DIR/outcome.partial.json (or outcome.json) and writes
  DIR/height.png  quad landing-gear and deck heights over time, touchdown marked (the paper's Fig. 9)
  DIR/track.png   horizontal track of the quad over the (moving) pad
  DIR/states.png  the pilot's state over time
"""
import csv, json, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

STATES = ["initialization", "inspection", "holding", "descending", "ascending", "compensation", "landing"]


def main(d):
    rows = list(csv.DictReader(open(os.path.join(d, "trajectory.csv"))))
    if not rows:
        return
    op = os.path.join(d, "outcome.partial.json")
    o = json.load(open(op if os.path.exists(op) else os.path.join(d, "outcome.json")))
    col = lambda k: [float(r[k]) for r in rows]
    t = col("t_s")
    td = o.get("touchdown_time_s")

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, col("gear_z_m"), label="quad (landing gear)")
    ax.plot(t, col("deck_z_m"), label="deck (pad surface)")
    if td is not None:
        ax.axvline(td, color="k", ls="--", lw=1, label=f"touchdown {td:.2f} s")
    ax.set_xlabel("time [s]"); ax.set_ylabel("height [m]"); ax.grid(True); ax.legend()
    ax.set_title(f"seed {o.get('seed')}: landed={o.get('landed')} unsafe={o.get('unsafe')}")
    fig.tight_layout(); fig.savefig(os.path.join(d, "height.png"), dpi=110); plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 6))
    dx, dy = col("deck_x_m"), col("deck_y_m")
    ax.plot(dx, dy, label="pad centre")
    ax.plot([dx[0]], [dy[0]], "o", color="C0")
    # the pad's outline at the end of the run (axis-aligned: heading not drawn)
    hx, hy = o.get("pad_half_size_m", [0.35, 0.35])
    ax.plot([dx[-1] - hx, dx[-1] + hx, dx[-1] + hx, dx[-1] - hx, dx[-1] - hx],
            [dy[-1] - hy, dy[-1] - hy, dy[-1] + hy, dy[-1] + hy, dy[-1] - hy], color="C0", lw=1)
    ax.plot(col("x_m"), col("y_m"), label="quad")
    ax.plot(col("sp_x_m"), col("sp_y_m"), lw=0.7, alpha=0.6, label="setpoint")
    gx = [float(r["pad_gps_x_m"]) for r in rows if r["pad_gps_x_m"] not in ("nan", "-nan")]
    gy = [float(r["pad_gps_y_m"]) for r in rows if r["pad_gps_y_m"] not in ("nan", "-nan")]
    ax.plot(gx, gy, ".", ms=1, alpha=0.3, label="announced pad (GPS)")
    ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.axis("equal"); ax.grid(True); ax.legend()
    fig.tight_layout(); fig.savefig(os.path.join(d, "track.png"), dpi=110); plt.close(fig)

    names = STATES + sorted({r["state"] for r in rows} - set(STATES))
    fig, ax = plt.subplots(figsize=(9, 3))
    ax.step(t, [names.index(r["state"]) for r in rows], where="post")
    ax.set_yticks(range(len(names))); ax.set_yticklabels(names)
    ax.set_xlabel("time [s]"); ax.grid(True)
    fig.tight_layout(); fig.savefig(os.path.join(d, "states.png"), dpi=110); plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
