#!/usr/bin/python3
"""damage_extent.py — the crack numbers of chao_metrics.py at any snapshot of a run, from the damage field
instead of crack_map.csv (which a run writes only at its end): for comparing resolutions at a common time, and
runs stopped before their end (docs/validation.md, convergence).

    damage_extent.py OUT_DIR [OUT_DIR ...] --at T_S [--damage D] [--markdown]

For each OUT_DIR, the snapshot of particles.pvd nearest T_S (fields "damage", "displacement"): the particles
whose damage (broken / initial links) is at least D (default 0.25: a particle beside a crack plane loses a
third to a half of its links at any resolution, since supports scale with the spacing) form the crack. They
are clustered like the links of crack_map.png (within two in-plane spacings), and the clusters touching the
notch region give, per side of the notch, the axial length past the notch end, the circumferential extent and
whether it branched (reaches 30° on both sides of the notch line) — the definitions of chao_metrics.py. With a
cohesive law a particle counts from the step its disc was placed, before its ties open, so these lengths lead
crack_map.csv's (which counts separated links) by the cohesive zone.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import fracture  # noqa: E402
from chao_metrics import BRANCH_DEG, angular_extent_deg  # noqa: E402
from detfrac_vtu import read_pvd, read_vtu  # noqa: E402


def extent(out, at_s, damage_min=0.25):
    out = Path(out)
    info = fracture.run_info(out)
    series = read_pvd(out / "particles.pvd")
    t, f = min(series, key=lambda s: abs(s[0] - at_s))
    d = read_vtu(f)
    F = d["fields"]
    X = d["points"] - F["displacement"]
    dmg = F["damage"][:, 0]
    m = dmg >= damage_min
    z = X[m, 2]
    th = fracture.rel_deg(np.degrees(np.arctan2(X[m, 1], X[m, 0])) % 360.0, info["th0_deg"])
    res = {"out": str(out), "nodes": d["n"], "t_s": t, "damaged": int(m.sum())}
    z0, z1 = info["zc"] - 0.5 * info["ln"], info["zc"] + 0.5 * info["ln"]
    for side in ("upstream", "downstream"):
        res[side] = {"axial_length_m": 0.0, "circumferential_extent_deg": 0.0, "branched": False}
    if m.any():
        lab = fracture.clusters(z, th, info["rm"], 2 * info["spacing"])
        near = np.abs(z - info["zc"]) <= 0.5 * info["ln"] + 2.5 * info["spacing"]
        on = np.isin(lab, np.unique(lab[near]))
        for side, mask, reach in (("upstream", on & (z < z0), lambda v: z0 - v.min()),
                                  ("downstream", on & (z > z1), lambda v: v.max() - z1)):
            if mask.any():
                ts = th[mask]
                res[side] = {"axial_length_m": float(reach(z[mask])),
                             "circumferential_extent_deg": angular_extent_deg(ts),
                             "branched": bool(ts.min() <= -BRANCH_DEG and ts.max() >= BRANCH_DEG)}
    return res


def main(argv):
    if "--at" not in argv:
        print(__doc__)
        return 2
    at = float(argv[argv.index("--at") + 1])
    dmin = float(argv[argv.index("--damage") + 1]) if "--damage" in argv else 0.25
    outs = [a for i, a in enumerate(argv) if not a.startswith("--") and (i == 0 or argv[i - 1] not in ("--at", "--damage"))]
    rows = [extent(o, at, dmin) for o in outs]
    if "--markdown" in argv:
        print("| run | particles | snapshot (ms) | damaged particles | axial past the notch, up / down (mm) | "
              "circumferential extent, up / down (°) | branched, up / down |")
        print("|---|---|---|---|---|---|---|")
        for r in rows:
            u, w = r["upstream"], r["downstream"]
            print(f"| {Path(r['out']).name} | {r['nodes']:,} | {r['t_s'] * 1e3:.3f} | {r['damaged']:,} | "
                  f"{u['axial_length_m'] * 1e3:.0f} / {w['axial_length_m'] * 1e3:.0f} | "
                  f"{u['circumferential_extent_deg']:.0f} / {w['circumferential_extent_deg']:.0f} | "
                  f"{'yes' if u['branched'] else 'no'} / {'yes' if w['branched'] else 'no'} |")
    else:
        for r in rows:
            print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
