#!/usr/bin/python3
"""cohesive_ties.py — the state of the cohesive ties (src/detfrac/fracture/cohesive.*; docs/theory.md §6b) in a
run's checkpoint: how many opened, and for those still shut, how far they have turned, their opening q in
units of q_c, and how far the links they hold have stretched since the tie was inserted.

    /usr/bin/python3 scripts/validation/cohesive_ties.py OUT_DIR [--json FILE]

Reads OUT_DIR/checkpoint.h5 (needs python3-h5py). For each tie: its rotation since insertion (the best-fit
rotation of its particles weighted by |R_k|, Kabsch, as the solver does from session 8), the opening measured
in that rotated frame (q_obj, what the solver uses from session 8) and in the fixed frame (q_fixed, before),
and the largest growth of the length of its links since insertion. A shut tie whose links grew by
millimetres has faces apart: it joins the two sides in the severance test while holding nothing.
"""
import json
import sys
from pathlib import Path

import numpy as np


def kabsch(x, x0, w):
    c = (w[:, None] * x).sum(0) / w.sum()
    c0 = (w[:, None] * x0).sum(0) / w.sum()
    H = ((x - c) * w[:, None]).T @ (x0 - c0)
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(U @ Vt))
    return U @ np.diag([1.0, 1.0, d]) @ Vt  # x - c ~ Q (x0 - c0)


def ties(out):
    import h5py

    with h5py.File(Path(out) / "checkpoint.h5", "r") as f:
        x = f["solid.x"][:]
        part = f["cohesive.particle"][:, 0]
        R = f["cohesive.force"][:]
        x0 = f["cohesive.x0"][:]
        off = f["cohesive.tie_offset"][:, 0]
        links = f["cohesive.tie_links_open"][:]
        sc = f["cohesive.tie_norm_qc_qmax_area_qu"][:]
        ab = f["fracture.broken_ab"][:]
    rows = []
    for t in range(len(links)):
        s = slice(off[t], off[t + 1])
        p = part[s]
        nR, qc = sc[t, 0], sc[t, 1]
        if not (nR > 0 and qc > 0):
            continue
        w = np.linalg.norm(R[s], axis=1)
        Q = kabsch(x[p], x0[s], w)
        q_fixed = (R[s] * (x[p] - x0[s])).sum() / nR
        q_obj = (R[s] * (x[p] @ Q - x0[s])).sum() / nR  # rows of x Q = (Q^T x)^T
        angle = np.degrees(np.arccos(np.clip((np.trace(Q) - 1) / 2, -1, 1)))
        at = {int(pp): xx for pp, xx in zip(p, x0[s])}
        grow = [np.linalg.norm(x[a] - x[b]) - np.linalg.norm(at[a] - at[b])
                for a, b in ab[links[t, 0]:links[t, 1]] if a in at and b in at]
        rows.append((bool(links[t, 2]), angle, q_fixed / qc, q_obj / qc, max(grow) if grow else np.nan))
    return rows


def summary(rows):
    shut = [r for r in rows if not r[0]]
    out = {"ties": len(rows), "open": len(rows) - len(shut), "shut": len(shut)}
    if shut:
        a = np.array([r[1:] for r in shut], dtype=float)
        q = [10, 50, 90]
        out["shut_rotation_deg_p10_50_90"] = np.percentile(a[:, 0], q).round(1).tolist()
        out["shut_q_fixed_over_qc_p10_50_90"] = np.percentile(a[:, 1], q).round(2).tolist()
        out["shut_q_rotated_over_qc_p10_50_90"] = np.percentile(a[:, 2], q).round(2).tolist()
        out["shut_link_growth_mm_p10_50_90"] = (1e3 * np.nanpercentile(a[:, 3], q)).round(2).tolist()
        out["shut_with_links_grown_over_0p5_mm"] = int(np.sum(a[:, 3] > 5e-4))
    return out


def main(argv):
    outs = [a for a in argv if not a.startswith("--")]
    js = argv[argv.index("--json") + 1] if "--json" in argv else None
    if js:
        outs.remove(js)
    if len(outs) != 1:
        print(__doc__)
        return 2
    try:
        res = summary(ties(outs[0]))
    except (OSError, KeyError) as e:
        print(f"cohesive_ties: {outs[0]}: {e}", file=sys.stderr)
        return 1
    print(json.dumps(res, indent=1))
    if js:
        Path(js).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
