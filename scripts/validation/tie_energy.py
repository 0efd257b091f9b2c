#!/usr/bin/python3
"""tie_energy.py — what each cohesive tie of a run has taken against the G_c A it should take to open
(src/detfrac/fracture/cohesive.*; docs/theory.md §6b "A held tie opens having taken less than G_c A").

    /usr/bin/python3 scripts/validation/tie_energy.py OUT_DIR [OUT_DIR ...] [--markdown]

Reads each OUT_DIR/checkpoint.h5 (a run writes one at its end; needs python3-h5py). For every tie with a force
(G_c A = ½ |R| q_c > 0) its net work W (cohesive.tie_work_J) over G_c A, by state: opened by softening, dropped
(shut past its branch by a whole q_c, opened without paying), live. For the opened ones also the share within
1 % of 1/(1 + q_u/q_c), what a bounded tie held at insertion and opened all the way takes (the closed form of
theory.md §6b), and within 1 % of 1, a tie never held (or any tie of the exact law). The sums are the ties' work
and their G_c A in joules.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import script_args  # noqa: E402


def tie_table(path):
    """Per tie: G_c A (J), net work (J), state ('opened', 'dropped', 'live') and q_u/q_c."""
    import h5py

    with h5py.File(path, "r") as f:
        if "cohesive.tie_norm_qc_qmax_area_qu" not in f or "cohesive.tie_work_J" not in f:
            return None
        sc = f["cohesive.tie_norm_qc_qmax_area_qu"][:]
        links = f["cohesive.tie_links_open"][:]
        work = f["cohesive.tie_work_J"][:].ravel()
    norm, qc, _, _, qu = sc.T
    gca = 0.5 * norm * qc
    state = np.array(["live", "opened", "dropped"])[links[:, 2]]
    ok = gca > 0
    ratio = np.divide(qu, qc, out=np.zeros_like(qu), where=qc > 0)
    return gca[ok], work[ok], state[ok], ratio[ok]


def summarise(gca, work, state, ratio):
    """One dict per state with the figures of the docstring."""
    rows = []
    for name in ("opened", "dropped", "live"):
        m = state == name
        if not m.any():
            continue
        r = work[m] / gca[m]
        row = dict(state=name, n=int(m.sum()), mean=float(r.mean()), median=float(np.median(r)),
                   p10=float(np.percentile(r, 10)), p90=float(np.percentile(r, 90)),
                   work_J=float(work[m].sum()), gca_J=float(gca[m].sum()))
        if name == "opened":
            held = 1 / (1 + ratio[m])
            row["at_insertion_hold"] = float(np.mean(np.abs(r - held) < 0.01 * held))
            row["whole"] = float(np.mean(np.abs(r - 1) < 0.01))
        rows.append(row)
    return rows


def main(argv):
    ap = script_args.parser("tie_energy.py", __doc__, "OUT_DIR")
    args = ap.parse_args(argv)
    out = []
    for run in args.runs:
        path = Path(run) / "checkpoint.h5"
        if not path.is_file():
            script_args.refuse(f"tie_energy.py: {path} not found (a run's output folder, after its end, is needed)")
        t = tie_table(path)
        if t is None:
            script_args.refuse(f"tie_energy.py: {path} has no cohesive ties with their work (fracture.energy = 0, "
                               "or a checkpoint from before session 34)")
        out.append((run, summarise(*t)))
    if args.markdown:
        print("| run | ties | n | W / G_c A: mean, median (p10–p90) | held at insertion / whole (opened) | Σ W / Σ G_c A (J) |")
        print("|---|---|---|---|---|---|")
    for run, rows in out:
        for row in rows:
            shares = (f"{100 * row['at_insertion_hold']:.0f} % / {100 * row['whole']:.0f} %"
                      if "whole" in row else "")
            if args.markdown:
                print(f"| {run} | {row['state']} | {row['n']} | {row['mean']:.3f}, {row['median']:.3f} "
                      f"({row['p10']:.3f}–{row['p90']:.3f}) | {shares} | {row['work_J']:.3f} / {row['gca_J']:.3f} |")
            else:
                print(f"{run} {row['state']:8s} {row['n']:6d}  W/GcA mean {row['mean']:.3f} median {row['median']:.3f} "
                      f"p10 {row['p10']:.3f} p90 {row['p90']:.3f}  {shares}  {row['work_J']:.3f} J of {row['gca_J']:.3f} J")


if __name__ == "__main__":
    main(sys.argv[1:])
