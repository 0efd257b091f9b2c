#!/usr/bin/python3
"""ligament_history.py — how long runs approach severance or arrest: each side's ligament (the particles a
ring round the tube must cut to sever that side, LinkBreaker::ligament_particles through joining links; the
summary's ligament_particles_*) from the runs' ligament_history.csv (written every output.ligament_interval,
docs/outputs.md), side by side at chosen times, how long each side has stood, and a picture.

    /usr/bin/python3 scripts/validation/ligament_history.py DIR[=LABEL] ... [--at T1,T2,... (ms)]
        [--markdown] [--png FILE] [--ensemble [--arrest-window W (ms, default 0.5)] [--against LABEL]]

Rows are taken as the last row at or before T + 1 µs (the rows fall on the solid's steps, a few ns past the
interval's multiples); "—" before the first row or past the last. "standing since" is the time of the last row whose value differs from the row before
(the ligament never rises, so this is its last fall); a side severs when its ligament reaches 0. The intact
tube's ligament (ligament_intact_particles_* of summary.json, 288 on the 140k Chao tube) scales the picture.

--ensemble: runs that share a LABEL are members of one ensemble (the 140k Chao tube near its cracking threshold
is chaotic: a change of the step's safety factor in the fourth digit, or a percent of load, moves it by more than
the difference between the notches, docs/validation.md "Session 28"), and each ensemble gets a row per time:
how many members reached it, how many of those had severed each side by then, and the median and range of each
side's ligament. "standing" counts the members whose side, cracked but unsevered, has stood unchanged for at
least the arrest window up to their last row (a finite window cannot prove arrest; the count says which members are
candidates). The picture then colours by ensemble.

--against LABEL (with --ensemble): is each other ensemble nearer severance than that one beyond the chaos? Per
side, at each --at time (the members that reached it) and at the members' last rows: the Mann-Whitney U, the
pairs (member, reference member) whose ligament is the smaller, ties ½, of n_a n_b, and its one-sided p, the
chance of a U at least as large if the two ensembles' members were exchangeable draws of one (exact over every
split of the pooled members, crack_ensemble.mann_whitney_p). U = n_a n_b with p = 1/C(n_a + n_b, n_a) is the
strongest a pair of ensembles of that size can show: 1/10 for 2 against 3 members, 1/252 for 5 against 5.
"""
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import crack_ensemble  # noqa: E402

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


def groups(runs):
    """The runs by label, in the order the labels first appear."""
    out = {}
    for r in runs:
        out.setdefault(r["label"], []).append(r)
    return out


def standing(r, side, window_s):
    """True if the side has cracked (its ligament below the intact one), is unsevered, and has stood unchanged
    for at least window_s up to its last row. A side that never cracked is intact, not arrested."""
    intact = r[f"intact_{side}"] or int(r[side][0])
    v = r[side]
    return bool(0 < v[-1] < intact
            and r["t_s"][-1] - standing_since(r["t_s"], v) >= window_s - ROW_TOLERANCE_S)


def ensemble_rows(runs, at_ms, window_ms):
    """Per ensemble and time: dicts of label, n (members), t_ms, reached, and per side severed (count by then),
    median, lo, hi (of the members that reached t). A last row per ensemble (t_ms None) takes each member at its
    own last row and adds the standing count and the members' last times."""
    rows = []
    for label, members in groups(runs).items():
        for t in list(at_ms) + [None]:
            row = {"label": label, "n": len(members), "t_ms": t}
            if t is None:
                vals = {side: [int(r[side][-1]) for r in members] for side in ("up", "down")}
                row["reached"] = len(members)
                row["last_ms"] = [float(r["t_s"][-1] * 1e3) for r in members]
                for side in ("up", "down"):
                    row[f"{side}_standing"] = int(sum(standing(r, side, window_ms * 1e-3) for r in members))
            else:
                vals = {side: [v for v in (value_at(r["t_s"], r[side], t * 1e-3) for r in members) if v is not None]
                        for side in ("up", "down")}
                row["reached"] = len(vals["up"])
            for side in ("up", "down"):
                v = vals[side]
                row[f"{side}_severed"] = sum(x <= 0 for x in v)
                row[f"{side}_median"] = float(np.median(v)) if v else None
                row[f"{side}_lo"] = min(v) if v else None
                row[f"{side}_hi"] = max(v) if v else None
            rows.append(row)
    return rows


def ensemble_markdown(rows, window_ms):
    def side(r, s):
        if not r["reached"]:
            return "—"
        med = r[f"{s}_median"]
        text = f"{r[f'{s}_severed']} severed; {med:g} [{r[f'{s}_lo']}–{r[f'{s}_hi']}]"
        if r["t_ms"] is None:
            text += f"; {r[f'{s}_standing']} standing ≥ {window_ms:g} ms"
        return text

    lines = ["| ensemble | t (ms) | members there | upstream: severed; median [range] | downstream: the same |",
             "|---|---|---|---|---|"]
    for r in rows:
        when = f"{r['t_ms']:g}" if r["t_ms"] is not None else \
            "last row (" + ", ".join(f"{x:.3f}" for x in r["last_ms"]) + ")"
        lines.append(f"| {r['label']} | {when} | {r['reached']} of {r['n']} | {side(r, 'up')} | {side(r, 'down')} |")
    return "\n".join(lines)


def compare_rows(runs, at_ms, against):
    """Per other ensemble and time (None: the members' last rows): dicts of label, t_ms, and per side n (members
    there), n_ref, u (pairs with the member's ligament below the reference member's, ties ½) and p (one-sided,
    exact while crack_ensemble.mann_whitney_p can enumerate), p_exact."""
    ens = groups(runs)
    ref = ens[against]

    def values(members, side, t):
        if t is None:
            return [int(r[side][-1]) for r in members]
        return [v for v in (value_at(r["t_s"], r[side], t * 1e-3) for r in members) if v is not None]

    rows = []
    for label, members in ens.items():
        if label == against:
            continue
        for t in list(at_ms) + [None]:
            row = {"label": label, "against": against, "t_ms": t}
            for side in ("up", "down"):
                a, b = values(members, side, t), values(ref, side, t)
                row[f"{side}_n"], row[f"{side}_n_ref"] = len(a), len(b)
                if a and b:
                    # The reference above the member is the member nearer severance.
                    row[f"{side}_u"] = crack_ensemble.mann_whitney(b, a)[0]
                    row[f"{side}_p"], row[f"{side}_p_exact"] = crack_ensemble.mann_whitney_p(b, a)
                else:
                    row[f"{side}_u"] = row[f"{side}_p"] = row[f"{side}_p_exact"] = None
            rows.append(row)
    return rows


def compare_markdown(rows):
    def side(r, s):
        if r[f"{s}_u"] is None:
            return "—"
        p = f"p = {r[f'{s}_p']:.3g}" + ("" if r[f"{s}_p_exact"] else " (normal)")
        return f"U = {r[f'{s}_u']:g} of {r[f'{s}_n'] * r[f'{s}_n_ref']} ({r[f'{s}_n']} × {r[f'{s}_n_ref']}); {p}"

    lines = ["| ensemble | against | t (ms) | upstream: pairs nearer severance, U; one-sided p | downstream: the same |",
             "|---|---|---|---|---|"]
    for r in rows:
        when = f"{r['t_ms']:g}" if r["t_ms"] is not None else "last rows"
        lines.append(f"| {r['label']} | {r['against']} | {when} | {side(r, 'up')} | {side(r, 'down')} |")
    return "\n".join(lines)


def picture(runs, png, by_ensemble=False):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    colour = {label: f"C{k}" for k, label in enumerate(groups(runs))}
    labelled = set()
    for k, r in enumerate(runs):
        c = colour[r["label"]] if by_ensemble else f"C{k}"
        for side, style in (("up", "-"), ("down", "--")):
            intact = r[f"intact_{side}"] or max(r[side][0], 1)
            name = f"{r['label']}, {'upstream' if side == 'up' else 'downstream'}"
            ax.step(r["t_s"] * 1e3, r[side] / intact, style, where="post", color=c,
                    alpha=0.7 if by_ensemble else 1.0, label=None if name in labelled else name)
            labelled.add(name)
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
    opts = {"--at": None, "--png": None, "--arrest-window": "0.5", "--against": None}
    args, k = [], 0
    while k < len(argv):
        if argv[k] in opts and k + 1 < len(argv):
            opts[argv[k]] = argv[k + 1]
            k += 2
        elif argv[k] in ("--markdown", "--ensemble"):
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
    try:
        window_ms = float(opts["--arrest-window"])
        if not window_ms > 0:
            raise ValueError
    except ValueError:
        print(f"ligament_history: --arrest-window {opts['--arrest-window']}: expected a positive time in ms",
              file=sys.stderr)
        return 2
    runs = []
    for a in args:
        try:
            runs.append(load(a))
        except (OSError, ValueError, KeyError) as e:
            print(f"ligament_history: {a}: {e}", file=sys.stderr)
            return 1
    if opts["--against"] is not None:
        labels = list(groups(runs))
        if "--ensemble" not in argv or opts["--against"] not in labels:
            print(f"ligament_history: --against {opts['--against']}: expected, with --ensemble, one of the labels "
                  f"given ({', '.join(labels)})", file=sys.stderr)
            return 2
    if "--ensemble" in argv:
        rows = ensemble_rows(runs, at_ms, window_ms)
        if "--markdown" in argv:
            print(ensemble_markdown(rows, window_ms))
        else:
            for row in rows:
                print(json.dumps(row))
        if opts["--against"] is not None:
            comp = compare_rows(runs, at_ms, opts["--against"])
            if "--markdown" in argv:
                print()
                print(compare_markdown(comp))
            else:
                for row in comp:
                    print(json.dumps(row))
    elif "--markdown" in argv:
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
        picture(runs, opts["--png"], by_ensemble="--ensemble" in argv)
        print(f"wrote {opts['--png']}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
