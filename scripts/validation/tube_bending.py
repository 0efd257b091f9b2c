#!/usr/bin/python3
"""Does a Chao tube bend as a beam, and is that what cracks it near its clamped ends? Issue 7: the jittered
Chao runs of session 16 cracked 30-65 mm from the clamped ends from 0.74 ms on, far from the notch. The
suspicion was lateral bending: the gas pushes on the whole bore except where the cracks are open, so the net
side force on a notched tube points away from its openings, and a clamped-clamped beam carries its largest
bending moment at the clamps, with tension on the side of the openings there (Timoshenko, Strength of
Materials I, the built-in beam: M_end = -F L / 8 for a central load F, M_mid = +F L / 8). Such a crack is
circumferential (the axial stress opens it) and sits at the angle where the axial stress's bending part pulls.

    /usr/bin/python3 scripts/validation/tube_bending.py OUT_DIR [--times T1,T2,...] [--bin MM] [--png FILE]

Reads OUT_DIR's particles.pvd (the snapshots need the displacement and stress fields), resolved.toml and
crack_map.csv. For each snapshot time asked for (default: every 0.2 ms), and each axial section of the
reference tube (bins of --bin mm, default 20), over the particles still attached (not eroded, damage < 1):
  * the section's lateral deflection: the mean in-plane displacement (u_x, u_y) of its particles, as a
    magnitude (mm) and the angle it points to (deg, atan2 convention of crack_map.csv);
  * the axial stress split as a beam's, by least squares over the section's particles:
    sigma_zz(theta) = a + b cos(theta) + c sin(theta): a is the axial membrane stress, sqrt(b^2 + c^2) the
    bending stress at the outer fibre and atan2(c, b) the angle of its tension side; the bending moment is
    then M = sqrt(b^2 + c^2) pi R^2 h (thin tube, I = pi R^3 h);
  * the breaks within 100 mm of either end by then (crack_map.csv), their angles and axial spread;
and, over every snapshot, the largest bending stress of the sections next to each clamp.
A pure membrane bulge has b = c = 0 and no deflection; a beam bent by a side force F has M growing towards
the clamps with its tension side opposite at the ends and the middle. The picture (--png, default
OUT_DIR/tube_bending.png) draws the deflection along the tube, the bending stress along it (signed: + where
the tension side faces the notch), and the bending stress at the sections nearest the ends against time,
with the end breaks' times.
"""
import math
import sys
import tomllib
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
from detfrac_vtu import read_pvd, read_vtu  # noqa: E402

END_ZONE_M = 0.100


def parse_mm(s):
    v, unit = s.split()
    return float(v) * {"mm": 1e-3, "m": 1.0}[unit]


def sections(snap, length_m, bin_m):
    x = snap["points"]
    f = snap["fields"]
    if "displacement" not in f or "stress" not in f:
        raise SystemExit("tube_bending.py: the snapshots need the displacement and stress fields (output.fields)")
    u = f["displacement"]
    X = x - u
    attached = np.ones(len(x), bool)
    if "eroded" in f:
        attached &= f["eroded"][:, 0] < 0.5
    if "damage" in f:
        attached &= f["damage"][:, 0] < 1.0
    theta = np.arctan2(X[:, 1], X[:, 0])
    nbin = int(round(length_m / bin_m))
    k = np.clip((X[:, 2] / bin_m).astype(int), 0, nbin - 1)
    szz = f["stress"][:, 2]
    rows = []
    for b in range(nbin):
        m = attached & (k == b)
        if m.sum() < 8:
            rows.append(None)
            continue
        ux, uy = u[m, 0].mean(), u[m, 1].mean()
        A = np.column_stack([np.ones(m.sum()), np.cos(theta[m]), np.sin(theta[m])])
        coef, *_ = np.linalg.lstsq(A, szz[m], rcond=None)
        a, bc, cs = coef
        rows.append({
            "z_m": (b + 0.5) * bin_m,
            "defl_mm": 1e3 * math.hypot(ux, uy),
            "defl_deg": math.degrees(math.atan2(uy, ux)) % 360.0,
            "membrane_MPa": a / 1e6,
            "bending_MPa": math.hypot(bc, cs) / 1e6,
            "tension_deg": math.degrees(math.atan2(cs, bc)) % 360.0,
            "attached": int(m.sum()),
        })
    return rows


def end_breaks(out, length_m, until_s):
    path = out / "crack_map.csv"
    if not path.exists():
        return []
    d = np.genfromtxt(path, delimiter=",", names=True)
    if d.size == 0:
        return []
    d = np.atleast_1d(d)
    m = (d["time_s"] <= until_s) & ((d["z_m"] < END_ZONE_M) | (d["z_m"] > length_m - END_ZONE_M))
    return list(zip(d["z_m"][m], d["theta_deg"][m], d["time_s"][m]))


def describe_breaks(br, length_m):
    out = []
    for name, sel in (("upstream end", lambda z: z < END_ZONE_M), ("downstream end", lambda z: z > length_m - END_ZONE_M)):
        pts = [(z, t, s) for z, t, s in br if sel(z)]
        if not pts:
            out.append(f"  {name}: no breaks")
            continue
        z = np.array([p[0] for p in pts])
        th = np.array([p[1] for p in pts])
        ts = np.array([p[2] for p in pts])
        # the angular spread round the circle: 360 less the largest gap between sorted angles
        s = np.sort(th)
        gaps = np.diff(np.concatenate([s, [s[0] + 360.0]]))
        spread = 360.0 - gaps.max()
        mean_dir = math.degrees(math.atan2(np.sin(np.radians(th)).mean(), np.cos(np.radians(th)).mean())) % 360
        out.append(f"  {name}: {len(pts)} breaks from {ts.min() * 1e3:.3f} ms, z {1e3 * z.min():.0f}-{1e3 * z.max():.0f} mm "
                   f"(spread {1e3 * (z.max() - z.min()):.0f} mm), theta spread {spread:.0f} deg about {mean_dir:.0f} deg")
    return out


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    out = Path(argv[0])
    times = None
    bin_mm = 20.0
    png = out / "tube_bending.png"
    i = 1
    while i < len(argv):
        if argv[i] == "--times":
            times = [float(t) for t in argv[i + 1].split(",")]
            i += 2
        elif argv[i] == "--bin":
            bin_mm = float(argv[i + 1])
            i += 2
        elif argv[i] == "--png":
            png = Path(argv[i + 1])
            i += 2
        else:
            print(f"tube_bending.py: unknown argument {argv[i]}", file=sys.stderr)
            return 2
    if not (out / "particles.pvd").exists():
        print(f"tube_bending.py: {out}/particles.pvd not found (a detfrac run directory with snapshots)", file=sys.stderr)
        return 2
    deck = tomllib.loads((out / "resolved.toml").read_text())
    length_m = parse_mm(deck["tube"]["length"])
    R_m = parse_mm(deck["tube"]["inner_radius"]) + 0.5 * parse_mm(deck["tube"]["wall_thickness"])
    h_m = parse_mm(deck["tube"]["wall_thickness"])
    series = read_pvd(out / "particles.pvd")
    t_all = np.array([t for t, _ in series])
    if times is None:
        times = [t for t in np.arange(2e-4, t_all.max() + 1e-9, 2e-4)]
    history = []  # (t, first section row, last section row, max deflection)
    picked = {}
    for t, path in series:
        rows = sections(read_vtu(path), length_m, bin_mm * 1e-3)
        good = [r for r in rows if r]
        history.append((t, rows[0], rows[-1], max(r["defl_mm"] for r in good)))
        half_gap = 0.5 * (t_all[1] - t_all[0]) if len(t_all) > 1 else 1e-12
        if any(abs(t - want) < half_gap for want in times):
            picked[t] = rows
    for t, rows in picked.items():
        print(f"t = {t * 1e3:.3f} ms  (sections of {bin_mm:.0f} mm; M = bending stress x pi R^2 h)")
        print("   z mm  defl mm  to deg  membrane MPa  bending MPa  tension at deg  M N m  attached")
        for r in rows:
            if r is None:
                continue
            M = r["bending_MPa"] * 1e6 * math.pi * R_m**2 * h_m
            print(f"  {1e3 * r['z_m']:5.0f}  {r['defl_mm']:7.2f}  {r['defl_deg']:6.0f}  {r['membrane_MPa']:12.1f}  "
                  f"{r['bending_MPa']:11.1f}  {r['tension_deg']:14.0f}  {M:5.0f}  {r['attached']:8d}")
        for line in describe_breaks(end_breaks(out, length_m, t), length_m):
            print(line)
    for k, name in ((1, "upstream"), (2, "downstream")):
        vals = [(h[k]["bending_MPa"], h[0], h[k]["tension_deg"]) for h in history if h[k]]
        if not vals:
            print(f"the {name} end section has too few attached particles in every snapshot")
            continue
        b, t, th = max(vals)
        print(f"largest bending at the {name} end section over the run: {b:.1f} MPa at {t * 1e3:.3f} ms, "
              f"tension at {th:.0f} deg")
    nz, nl = parse_mm(deck["notch"]["z_center"]), parse_mm(deck["notch"]["length"])
    th_n = float(deck["notch"]["theta"].split()[0])
    picture(history, picked, end_breaks(out, length_m, 1e9), length_m, (nz - nl / 2, nz + nl / 2, th_n), png)
    print(f"picture: {png}")
    return 0


def picture(history, picked, breaks, length_m, notch, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    z0, z1, th_n = notch
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(16, 4.5))
    for t, rows in picked.items():
        z = [1e3 * r["z_m"] for r in rows if r]
        w = [r["defl_mm"] for r in rows if r]
        # signed: + when the section's tension side faces the notch (theta of the notch line)
        sb = [r["bending_MPa"] * math.cos(math.radians(r["tension_deg"] - th_n)) for r in rows if r]
        a1.plot(z, w, label=f"{t * 1e3:.2f} ms")
        a2.plot(z, sb, label=f"{t * 1e3:.2f} ms")
    for a in (a1, a2):
        a.axvspan(1e3 * z0, 1e3 * z1, color="0.85", zorder=0)
        a.set_xlabel("z (mm, reference; grey: the notch)")
        a.legend(fontsize=8)
    a1.set_ylabel("mean sideways displacement of the section (mm)")
    a1.set_title("the tube's axis, displaced sideways\n(at the notch: the flaps, not an axis)")
    a2.axhline(0, color="k", lw=0.5)
    a2.set_ylabel("axial bending stress, outer fibre (MPa)")
    a2.set_title("bending along the tube\n(+: tension on the notch's side)")
    t = np.array([h[0] for h in history]) * 1e3
    up = [h[1]["bending_MPa"] if h[1] else np.nan for h in history]
    dn = [h[2]["bending_MPa"] if h[2] else np.nan for h in history]
    a3.plot(t, up, label="section next to the upstream end")
    a3.plot(t, dn, label="section next to the downstream end")
    for z, _, s in breaks:
        a3.axvline(s * 1e3, color="red" if z > 0.5 * length_m else "blue", alpha=0.05)
    a3.set_xlabel("t (ms)")
    a3.set_ylabel("axial bending stress, outer fibre (MPa)")
    a3.set_title("bending at the ends\n(vertical lines: breaks within 100 mm of an end)")
    a3.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
