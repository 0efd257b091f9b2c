#!/usr/bin/python3
"""How much of a run's crack runs along the particle lattice: the local direction of the crack path on the
unrolled wall, against the lattice's own directions (the rows round the tube, the columns along it, and its
two diagonals). Issue 7: in the Chao runs of sessions 13-14 every branch seemed to follow a diagonal; this
measures it, so that a randomised threshold (fracture.threshold_scatter) or arrangement (particles.jitter) can
be judged by a number (methods.md §5 (iii)).

    /usr/bin/python3 scripts/validation/crack_directions.py OUT_DIR [OUT_DIR ...] [--markdown] [--until T_S]
                                                            [--no-picture]

Method. The separated links of crack_map.csv outside the notch's axial range (the crack along the notch is
axial by construction), de-duplicated through the wall, on the unrolled mid-surface: s = R_m theta, z. For
each point, the principal axis of its neighbours within RADIUS_SPACINGS spacings (at least MIN_POINTS of
them, and elongated: the larger variance at least ELONGATION times the smaller) is the local path direction
phi in [0, 180), 0 round the tube, 90 along it. The lattice diagonal is at phi_d = atan(dz / (R_m dtheta))
with the lattice's own dz = L / n_z and dtheta = 2 pi / n_theta (n rounded from the deck's spacing as
geometry/tube.cpp does). Reported: the fraction of path points within BAND_DEG of the rows (0), columns (90)
and diagonals (phi_d, 180 - phi_d); for directions spread evenly these would be 2 BAND_DEG / 180 each for the
rows and the columns and twice that for the two diagonals (11 %, 11 %, 22 % at 10 deg). A picture
crack_directions.png (the histogram in 5 deg bins, the lattice directions marked) goes in each OUT_DIR.
"""
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import fracture  # noqa: E402

RADIUS_SPACINGS = 3.0
MIN_POINTS = 5
ELONGATION = 3.0
BAND_DEG = 10.0


def lattice(info):
    """(R_m dtheta, dz) of the particle lattice, in metres."""
    n_theta = max(1, round(2 * math.pi * info["rm"] / info["spacing"]))
    n_z = max(1, round(info["L"] / info["spacing"]))
    return 2 * math.pi * info["rm"] / n_theta, info["L"] / n_z


def directions(out, until_s=None):
    out = Path(out)
    info = fracture.run_info(out)
    cm = fracture.read_crack_map(out)
    keep = np.ones(len(cm["z"]), dtype=bool)
    if until_s is not None:
        keep &= cm["t"] <= until_s
    z0, z1 = info["zc"] - 0.5 * info["ln"], info["zc"] + 0.5 * info["ln"]
    keep &= (cm["z"] < z0) | (cm["z"] > z1)
    th = np.radians(fracture.rel_deg(cm["theta"][keep], info["th0_deg"]))
    z = cm["z"][keep]
    # The same midpoint in every layer pair: one point per (theta, z) to a micrometre.
    key = np.unique(np.round(np.column_stack([th * info["rm"], z]) * 1e6).astype(np.int64), axis=0)
    s_m, z_m = key[:, 0] * 1e-6, key[:, 1] * 1e-6
    ds_lat, dz_lat = lattice(info)
    radius = RADIUS_SPACINGS * info["spacing"]
    circ = 2 * math.pi * info["rm"]
    phi = []
    for i in range(len(s_m)):
        ds = (s_m - s_m[i] + 0.5 * circ) % circ - 0.5 * circ
        dz = z_m - z_m[i]
        near = ds * ds + dz * dz <= radius * radius
        if near.sum() < MIN_POINTS:
            continue
        pts = np.column_stack([ds[near], dz[near]])
        pts -= pts.mean(axis=0)
        w, v = np.linalg.eigh(pts.T @ pts)
        if w[1] < ELONGATION * max(w[0], 1e-30):
            continue
        phi.append(math.degrees(math.atan2(v[1, 1], v[0, 1])) % 180.0)
    phi = np.array(phi)
    phi_d = math.degrees(math.atan2(dz_lat, ds_lat))

    def near_dir(a):
        d = np.abs((phi - a + 90.0) % 180.0 - 90.0)
        return float(np.mean(d <= BAND_DEG)) if len(phi) else 0.0

    return {
        "case": info["case"], "out": str(out), "points": int(len(s_m)), "directed_points": int(len(phi)),
        "lattice_ds_m": ds_lat, "lattice_dz_m": dz_lat, "diagonal_deg": phi_d,
        "rows": near_dir(0.0), "columns": near_dir(90.0),
        "diagonals": near_dir(phi_d) + near_dir(180.0 - phi_d), "phi_deg": phi,
    }


def picture(res, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.6))
    bins = np.arange(0, 185, 5)
    ax.hist(res["phi_deg"], bins=bins, color="#4477aa", density=True)
    ax.axhline(1 / 180, color="0.4", ls=":", lw=1, label="directions spread evenly")
    for a, lab in ((0, "rows (round the tube)"), (90, "columns (along it)"), (res["diagonal_deg"], "diagonals"),
                   (180 - res["diagonal_deg"], None)):
        ax.axvline(a, color="#cc3311" if a not in (0, 90) else "#228833", lw=1.2, label=lab)
    ax.set_xlim(0, 180)
    ax.set_xticks(range(0, 181, 30))
    ax.set_xlabel("local crack direction on the unrolled wall, deg (0 round the tube, 90 along it)")
    ax.set_ylabel("fraction per deg")
    ax.set_title(f"{res['case']}: {res['directed_points']} path points; within {BAND_DEG:.0f} deg of the diagonals "
                 f"{100 * res['diagonals']:.0f} %, rows {100 * res['rows']:.0f} %, columns "
                 f"{100 * res['columns']:.0f} %", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 2 if not argv else 0
    markdown = "--markdown" in argv
    no_pic = "--no-picture" in argv
    until = None
    if "--until" in argv:
        until = float(argv[argv.index("--until") + 1])
    outs = [a for i, a in enumerate(argv) if not a.startswith("--") and (i == 0 or argv[i - 1] != "--until")]
    even = 2 * BAND_DEG / 180
    if markdown:
        print(f"| run | path points | within {BAND_DEG:.0f} deg of the diagonals (even {100 * 2 * even:.0f} %) | "
              f"rows (even {100 * even:.0f} %) | columns (even {100 * even:.0f} %) |")
        print("|---|---|---|---|---|")
    for o in outs:
        try:
            r = directions(o, until)
        except (OSError, ValueError) as e:
            print(f"crack_directions: {o}: {e}", file=sys.stderr)
            return 2
        if not no_pic and len(r["phi_deg"]):
            picture(r, Path(o) / "crack_directions.png")
        if markdown:
            print(f"| {Path(o).name} | {r['directed_points']} of {r['points']} | {100 * r['diagonals']:.0f} % | "
                  f"{100 * r['rows']:.0f} % | {100 * r['columns']:.0f} % |")
        else:
            print(f"{Path(o).name}: {r['directed_points']} of {r['points']} points directed; diagonal at "
                  f"{r['diagonal_deg']:.1f} deg; within {BAND_DEG:.0f} deg: diagonals {100 * r['diagonals']:.1f} %, "
                  f"rows {100 * r['rows']:.1f} %, columns {100 * r['columns']:.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
