#!/usr/bin/python3
"""energy_budget.py — where the load's work went in a Chao run, and when the cohesive ties gave energy back
(issue 7; docs/validation.md "Session 34"; the ties: docs/theory.md §6b "Cohesive law", src/detfrac/fracture/
cohesive.hpp).

    /usr/bin/python3 scripts/validation/energy_budget.py OUT_DIR[=LABEL] [OUT_DIR ...] [--at T1,T2,... (ms)]
                     [--bursts J] [--markdown]

Reads OUT_DIR/history.csv (one row per step; docs/outputs.md), OUT_DIR/gas_vent.csv (coupled venting only) and
OUT_DIR/ligament_history.csv. For each run and each time (default 0.5, 1, 1.5, 2, 3 ms of solid time) it prints
the load's work W_ext, the kinetic energy KE, the stress work W_σ (elastic plus plastic), the stored elastic
energy U, the tie work W_coh (work done on the cohesive ties), the kinetic energy the mass scaling removed
W_ms, the links broken, the mass added, the vents' open area and the share of the gas vented, and the
ligament up / down. The balance KE + W_σ + W_coh + W_ms = W_ext holds to history.csv's energy_error.

Why the bursts. A tie starts at the full force R the broken links carried, with an elastic unloading branch
of length q_u (at least the explicit step's stability length, cohesive.hpp). A tie whose faces close gives
back up to ½ (1 − D) |R| q_u, energy that no physical state stored: the material keeps its own stress through
the rebuild, so this potential is the tie's alone. --bursts J (default 0.5) lists every run of consecutive
steps in which W_coh fell by more than 1 % of J per step and by more than J in all: the time, the number of
steps, the fall of W_coh, the rise of KE over the same steps, and the links separated over them (a tie's links
separate when it opens fully).
"""
import bisect
import csv
import sys
from pathlib import Path

import script_args

COLUMNS = ("external_work_J", "kinetic_J", "stress_work_J", "strain_energy_J", "cohesive_J", "mass_scaling_J",
           "broken_links", "added_mass_kg")


def read_csv(path):
    """The header and the rows of a numeric CSV file, as floats."""
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        rows = [[float(v) for v in line] for line in r if line]
    return head, rows


def row_at(head, rows, t_s):
    """The first row at or after t_s (the last row if t_s is past the end), as a dict."""
    times = [x[0] for x in rows]
    i = min(bisect.bisect_left(times, t_s), len(rows) - 1)
    return dict(zip(head, rows[i]))


def budget(out, at_ms):
    """One dict per time of at_ms that the run reached: the budget's columns (see the module's docstring)."""
    out = Path(out)
    head, rows = read_csv(out / "history.csv")
    vent = read_csv(out / "gas_vent.csv") if (out / "gas_vent.csv").exists() else None
    lig = read_csv(out / "ligament_history.csv") if (out / "ligament_history.csv").exists() else None
    t_end = rows[-1][0]
    table = []
    for t_ms in at_ms:
        t = t_ms * 1e-3
        if t > t_end * (1 + 1e-6):
            break
        h = row_at(head, rows, t)
        r = {"t_ms": t_ms, **{k: h[k] for k in COLUMNS}}
        if vent:
            v = row_at(*vent, t)
            gas0 = vent[1][0][vent[0].index("gas_mass_kg")]
            r["open_area_cm2"] = v["open_area_m2"] * 1e4
            r["vented_pct"] = 100 * v["vented_mass_kg"] / gas0
        if lig:
            g = row_at(*lig, t)
            r["ligament"] = f"{g['ligament_upstream']:.0f} / {g['ligament_downstream']:.0f}"
        table.append(r)
    return table


def bursts(out, threshold_J):
    """Runs of consecutive steps in which the tie work fell by more than threshold_J / 100 per step and by more
    than threshold_J in all: (start time s, steps, fall of W_coh J, rise of KE J, links separated over them)."""
    head, rows = read_csv(Path(out) / "history.csv")
    it, ic, ik, il = (head.index(k) for k in ("time_s", "cohesive_J", "kinetic_J", "broken_links"))
    found, start = [], None
    for n in range(1, len(rows) + 1):
        falling = n < len(rows) and rows[n][ic] - rows[n - 1][ic] < -0.01 * threshold_J
        if falling and start is None:
            start = n - 1
        elif not falling and start is not None:
            fall = rows[n - 1][ic] - rows[start][ic]
            if fall < -threshold_J:
                links = rows[n - 1][il] - rows[start][il]
                found.append((rows[start][it], n - 1 - start, fall, rows[n - 1][ik] - rows[start][ik], links))
            start = None
    return found


def main(argv):
    ap = script_args.parser("energy_budget.py", __doc__, "OUT_DIR[=LABEL]")
    ap.add_argument("--at", type=script_args.floats, default=[0.5, 1, 1.5, 2, 3], help="ms, comma-separated")
    ap.add_argument("--bursts", type=float, default=0.5, help="J")
    a = ap.parse_args(argv)
    threshold, at_ms, md = a.bursts, a.at, a.markdown
    runs = [(path, label or Path(path).name) for path, _, label in (r.partition("=") for r in a.runs)]
    for path, label in runs:
        if not (Path(path) / "history.csv").exists():
            script_args.refuse(f"energy_budget.py: {path}/history.csv not found (a run's output folder is needed)")
    cols = ("t (ms)", "W_ext", "KE", "W_σ", "U", "W_coh", "W_ms", "links", "added (g)", "open (cm²)",
            "vented (%)", "ligament")
    for path, label in runs:
        print(f"\n{label} ({path})" if not md else f"\n**{label}**\n")
        print("| " + " | ".join(cols) + " |" if md else "  ".join(cols))
        if md:
            print("|" + "---|" * len(cols))
        for r in budget(path, at_ms):
            cells = [f"{r['t_ms']:g}", f"{r['external_work_J']:.0f}", f"{r['kinetic_J']:.0f}",
                     f"{r['stress_work_J']:.0f}", f"{r['strain_energy_J']:.1f}", f"{r['cohesive_J']:.1f}",
                     f"{r['mass_scaling_J']:.1f}", f"{r['broken_links']:.0f}", f"{r['added_mass_kg'] * 1e3:.1f}",
                     f"{r.get('open_area_cm2', float('nan')):.0f}", f"{r.get('vented_pct', float('nan')):.0f}",
                     r.get("ligament", "")]
            print("| " + " | ".join(cells) + " |" if md else "  ".join(cells))
        b = bursts(path, threshold)
        print(f"\ntie-work bursts (W_coh falling by more than {threshold:g} J): {len(b)}")
        for t, n, fall, dke, links in b:
            print(f"  t = {t * 1e3:.5f} ms, {n} steps: W_coh {fall:+.2f} J, KE {dke:+.2f} J, "
                  f"{links:.0f} links separated")


if __name__ == "__main__":
    main(sys.argv[1:])
