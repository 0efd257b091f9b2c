#!/usr/bin/python3
"""ligament_history.py — how long runs approach severance or arrest: each side's ligament (the particles a
ring round the tube must cut to sever that side, LinkBreaker::ligament_particles through joining links; the
summary's ligament_particles_*) from the runs' ligament_history.csv (written every output.ligament_interval,
docs/outputs.md), side by side at chosen times, how long each side has stood, and a picture.

    /usr/bin/python3 scripts/validation/ligament_history.py DIR[=LABEL] ... [--at T1,T2,... (ms)]
        [--markdown] [--png FILE]

Rows are taken as the last row at or before T + 1 µs (the rows fall on the solid's steps, a few ns past the
interval's multiples); "—" before the first row or past the last. "standing since" is the time of the last row whose value differs from the row before
(the ligament never rises, so this is its last fall); a side severs when its ligament reaches 0. The intact
tube's ligament (ligament_intact_particles_* of summary.json, 288 on the 140k Chao tube) scales the picture.
"""
import json
import sys
from pathlib import Path

import numpy as np

ROW_TOLERANCE_S = 1e-6


def load(arg):
    """One run: DIR or DIR=LABEL -> dict of label, t_s, up, down, intact_up, intact_down."""
    out, _, label = arg.partition("=")
    out = Path(out)
    h = np.genfromtxt(out / "ligament_history.csv", delimiter=",", names=True, ndmin=1)
    if h.size == 0:
        raise ValueError(f"{out / 'ligament_history.csv'}: no rows")
    f = json.loads((out / "summary.json").read_text()).get("fracture", {})
    return {"label": label or out.name, "t_s": np.atleast_1d(h["time_s"]),
            "up": np.atleast_1d(h["ligament_upstream"]).astype(int),
            "down": np.atleast_1d(h["ligament_downstream"]).astype(int),
            "intact_up": f.get("ligament_intact_particles_upstream"),
            "intact_down": f.get("ligament_intact_particles_downstream")}


def value_at(t_s, v, when_s):
    """The last row at or before when_s (+ ROW_TOLERANCE_S), or None outside the rows (before the first; past
    the last, where the run has not been)."""
    if when_s > t_s[-1] + ROW_TOLERANCE_S:
        return None
    k = int(np.searchsorted(t_s, when_s + ROW_TOLERANCE_S, side="right")) - 1
    return None if k < 0 else int(v[k])


def standing_since(t_s, v):
    """The time (s) of the side's last change, or of the first row if it never changed."""
    changed = np.nonzero(v[1:] != v[:-1])[0]
    return float(t_s[changed[-1] + 1]) if changed.size else float(t_s[0])


def severed_at(t_s, v):
    """The first row's time with no ligament left, or None."""
    k = np.nonzero(v <= 0)[0]
    return float(t_s[k[0]]) if k.size else None


def cell(a, b):
    return f"{'—' if a is None else a} / {'—' if b is None else b}"


def markdown(runs, at_ms):
    head = "| run | " + " | ".join(f"{t:g} ms" for t in at_ms) + " | last row (ms) | standing since, up / down (ms) |"
    lines = [head, "|" + "---|" * (len(at_ms) + 3)]
    for r in runs:
        vals = [cell(value_at(r["t_s"], r["up"], t * 1e-3), value_at(r["t_s"], r["down"], t * 1e-3))
                for t in at_ms]
        since = []
        for side in ("up", "down"):
            s = severed_at(r["t_s"], r[side])
            since.append(f"severed {s * 1e3:.3f}" if s is not None else f"{standing_since(r['t_s'], r[side]) * 1e3:.3f}")
        last = f"{r['t_s'][-1] * 1e3:.3f} ({r['up'][-1]} / {r['down'][-1]})"
        lines.append(f"| {r['label']} | " + " | ".join(vals) + f" | {last} | {since[0]} / {since[1]} |")
    return "\n".join(lines)


def picture(runs, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, r in enumerate(runs):
        c = f"C{k}"
        for side, style in (("up", "-"), ("down", "--")):
            intact = r[f"intact_{side}"] or max(r[side][0], 1)
            ax.step(r["t_s"] * 1e3, r[side] / intact, style, where="post", color=c,
                    label=f"{r['label']}, {'upstream' if side == 'up' else 'downstream'}")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("t (ms, solid clock)")
    ax.set_ylabel("ligament / intact ligament")
    ax.set_ylim(-0.03, 1.03)
    ax.set_title("Ligament to cut for severance (0 = severed)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    plt.close(fig)


def main(argv):
    opts = {"--at": None, "--png": None}
    args, k = [], 0
    while k < len(argv):
        if argv[k] in opts and k + 1 < len(argv):
            opts[argv[k]] = argv[k + 1]
            k += 2
        elif argv[k] == "--markdown":
            k += 1
        else:
            args.append(argv[k])
            k += 1
    if not args:
        print(__doc__)
        return 2
    try:
        at_ms = [float(t) for t in opts["--at"].split(",")] if opts["--at"] else []
    except ValueError:
        print(f"ligament_history: --at {opts['--at']}: expected times in ms separated by commas", file=sys.stderr)
        return 2
    runs = []
    for a in args:
        try:
            runs.append(load(a))
        except (OSError, ValueError, KeyError) as e:
            print(f"ligament_history: {a}: {e}", file=sys.stderr)
            return 1
    if "--markdown" in argv:
        print(markdown(runs, at_ms))
    else:
        for r in runs:
            row = {"run": r["label"], "last_row_s": float(r["t_s"][-1]),
                   "at_ms": {f"{t:g}": [value_at(r["t_s"], r["up"], t * 1e-3), value_at(r["t_s"], r["down"], t * 1e-3)]
                             for t in at_ms}}
            for side in ("up", "down"):
                row[f"{side}_last"] = int(r[side][-1])
                row[f"{side}_standing_since_s"] = standing_since(r["t_s"], r[side])
                row[f"{side}_severed_s"] = severed_at(r["t_s"], r[side])
            print(json.dumps(row))
    if opts["--png"]:
        picture(runs, opts["--png"])
        print(f"wrote {opts['--png']}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
