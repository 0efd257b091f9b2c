#!/usr/bin/python3
"""flap_motion.py — how far and how fast the flaps of a cracked Chao tube are thrown, against what the load
alone could give them (issue 7; docs/validation.md, "What shreds the flaps late", session 21).

    /usr/bin/python3 scripts/validation/flap_motion.py OUT_DIR [OUT_DIR ...] [--times T1,T2,...] [--near MM]
                     [--outward MM] [--markdown]

Why: the rigid-tube load (`load.venting = "none"`, the paper's one-way coupling) keeps pressing on a flap with
the bore's pressure however far the flap has opened, where in the experiment that gas escaped through the
cracks. A flap that the load alone drives, free of the wall, reaches the speed of a plate under its own
impulse (Newton's second law per unit area):

    v_free(t) = ∫_{t_open}^{t} p(t') dt' / (ρ h),

p the overpressure at the notch probe (`probes.csv`, column `pressure_notch`), t_open the first break
(`crack_map.csv`), ρ the density and h the wall thickness (`resolved.toml`). Flaps whose speed approaches
v_free are moved by the load, not held by the wall: past that point the rigid load is not a model of the tube.

For each snapshot of OUT_DIR/particles.pvd (default: the last; --times picks the nearest to each time) it
prints, from the displacement, velocity and mass_ratio fields:
  * the share of the kinetic energy within --near mm (default 60) of the notch centre (reference z);
  * the fraction of particles moved more than --outward mm (default 20) radially outward, the largest outward
    radial displacement, and the median and largest speed of those particles;
  * v_free at that time.
Masses are ρ V with one particle volume for all (exact on the regular lattice, whose particles share one
volume; on a jittered lattice an approximation) times the mass_ratio field (the selective mass scaling's
added mass); eroded particles count, as the debris they are.
"""
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import fracture  # noqa: E402
from detfrac_vtu import read_pvd, read_vtu  # noqa: E402


def snapshot_figures(snap, zc_m, near_m, outward_m):
    """The flap figures of one snapshot ({"points", "fields"} as read_vtu returns them)."""
    x = np.asarray(snap["points"], float)
    f = snap["fields"]
    u = np.asarray(f["displacement"], float)
    v = np.asarray(f["velocity"], float)
    w = np.asarray(f["mass_ratio"], float).reshape(-1) if "mass_ratio" in f else np.ones(len(x))
    X = x - u
    r_out = np.hypot(x[:, 0], x[:, 1]) - np.hypot(X[:, 0], X[:, 1])
    speed = np.sqrt((v**2).sum(axis=1))
    ke = w * speed**2  # the common ½ ρ V cancels in the share
    near = np.abs(X[:, 2] - zc_m) < near_m
    moved = r_out > outward_m
    return {
        "ke_share_near": float(ke[near].sum() / ke.sum()) if ke.sum() > 0 else 0.0,
        "moved_fraction": float(moved.mean()),
        "max_outward_m": float(r_out.max()),
        "median_speed_moved_m_s": float(np.median(speed[moved])) if moved.any() else 0.0,
        "max_speed_m_s": float(speed.max()),
    }


def free_flap_speed(t_s, p_pa, t_open_s, t_s_at, rho_kg_m3, h_m):
    """∫ p dt from t_open to t (trapezoids on the probe's samples, the ends interpolated) over ρ h."""
    t_s, p_pa = np.asarray(t_s, float), np.asarray(p_pa, float)
    if t_s_at <= t_open_s:
        return 0.0
    inside = (t_s > t_open_s) & (t_s < t_s_at)
    tt = np.concatenate([[t_open_s], t_s[inside], [t_s_at]])
    pp = np.concatenate([[np.interp(t_open_s, t_s, p_pa)], p_pa[inside], [np.interp(t_s_at, t_s, p_pa)]])
    return float(np.sum(0.5 * (pp[1:] + pp[:-1]) * np.diff(tt)) / (rho_kg_m3 * h_m))


def read_probe(out, column="pressure_notch"):
    path = out / "probes.csv"
    if not path.exists():
        return None
    d = np.genfromtxt(path, delimiter=",", names=True)
    if d.dtype.names is None or column not in d.dtype.names:
        return None
    return d["time_s"], d[column]


def run(out, times, near_m, outward_m):
    info = fracture.run_info(out)
    resolved = (out / "resolved.toml").read_text()
    rho = fracture.deck_value(resolved, "material", "density")
    rho = float(rho) if isinstance(rho, float) else 2719.0
    series = read_pvd(out / "particles.pvd")
    if not series:
        raise SystemExit(f"{out}/particles.pvd: no snapshots")
    picked = [series[-1]] if not times else [min(series, key=lambda s: abs(s[0] - t)) for t in times]
    cm = fracture.read_crack_map(out) if (out / "crack_map.csv").exists() else None
    t_open = float(cm["t"][0]) if cm is not None and len(cm["t"]) else None
    probe = read_probe(out)
    rows = []
    for t, path in picked:
        fig = snapshot_figures(read_vtu(path), info["zc"], near_m, outward_m)
        fig["time_s"] = t
        fig["v_free_m_s"] = (free_flap_speed(probe[0], probe[1], t_open, t, rho, info["h"])
                             if probe is not None and t_open is not None else math.nan)
        rows.append(fig)
    return rows


def main(argv):
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="+", type=Path)
    ap.add_argument("--times", default="", help="comma-separated times in s (nearest snapshots)")
    ap.add_argument("--near", type=float, default=60.0, help="mm from the notch centre counted as near")
    ap.add_argument("--outward", type=float, default=20.0, help="mm of outward radial motion counted as thrown")
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args(argv)
    times = [float(s) for s in a.times.split(",") if s.strip()]
    head = ("run", "t (ms)", f"KE share within {a.near:g} mm", f"moved out > {a.outward:g} mm", "max outward (mm)",
            "median / max speed of those (m/s)", "free flap ∫p dt/(ρh) (m/s)")
    if a.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
    for out in a.out:
        for r in run(out, times, a.near * 1e-3, a.outward * 1e-3):
            cells = (out.name, f"{r['time_s'] * 1e3:.3f}", f"{r['ke_share_near']:.2f}",
                     f"{100 * r['moved_fraction']:.1f} %", f"{1e3 * r['max_outward_m']:.0f}",
                     f"{r['median_speed_moved_m_s']:.0f} / {r['max_speed_m_s']:.0f}", f"{r['v_free_m_s']:.0f}")
            print(("| " + " | ".join(cells) + " |") if a.markdown else "  ".join(cells))


if __name__ == "__main__":
    main(sys.argv[1:])
