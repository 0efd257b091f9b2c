#!/usr/bin/python3
"""The beam split of scripts/validation/tube_bending.py against exact fields: on a cloud of points round a
tube, an axial stress sigma_zz = a + s cos(theta - phi) must come back as membrane a, bending s and tension
side phi in every section (the least-squares fit of a + b cos + c sin is exact for such a field); a rigid
sideways shift (u_x, u_y) as the deflection |u| pointing to atan2(u_y, u_x); eroded particles and fully
damaged ones (damage 1) left out, so a section whose loose particles carry a wild stress reads the same.
A pure pressure bulge (radial u, uniform sigma_zz) has no deflection and no bending.
Usage: test_tube_bending.py"""
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))
import tube_bending  # noqa: E402


def cloud(n_theta=40, n_z=60, length=0.6, r=0.0202, seed=3):
    rng = np.random.default_rng(seed)
    th = np.tile(np.linspace(0, 2 * math.pi, n_theta, endpoint=False), n_z) + rng.uniform(-0.02, 0.02, n_theta * n_z)
    z = np.repeat((np.arange(n_z) + 0.5) * length / n_z, n_theta)
    X = np.column_stack([r * np.cos(th), r * np.sin(th), z])
    return X, th


def snapshot(X, u, szz, eroded=None, damage=None):
    n = len(X)
    stress = np.zeros((n, 6))
    stress[:, 2] = szz
    f = {"displacement": u, "stress": stress, "eroded": np.zeros((n, 1)), "damage": np.zeros((n, 1))}
    if eroded is not None:
        f["eroded"][:, 0] = eroded
    if damage is not None:
        f["damage"][:, 0] = damage
    return {"points": X + u, "fields": f}


def main():
    fails = []
    length = 0.6
    X, th = cloud(length=length)
    a, s, phi = 40e6, 120e6, math.radians(200.0)
    ux, uy = -1.5e-3, 0.8e-3
    u = np.tile([ux, uy, 0.0], (len(X), 1))
    szz = a + s * np.cos(th - phi)
    # loose debris with an absurd stress must not enter any section
    eroded = np.zeros(len(X))
    eroded[::17] = 1
    damage = np.zeros(len(X))
    damage[5::23] = 1.0
    szz[eroded > 0] = 9e9
    szz[damage >= 1] = -9e9
    rows = tube_bending.sections(snapshot(X, u, szz, eroded, damage), length, 0.02)
    for r in rows:
        if r is None:
            fails.append("a section had too few particles")
            continue
        errs = (abs(r["membrane_MPa"] - a / 1e6), abs(r["bending_MPa"] - s / 1e6),
                abs((r["tension_deg"] - 200.0 + 180) % 360 - 180), abs(r["defl_mm"] - 1e3 * math.hypot(ux, uy)),
                abs((r["defl_deg"] - math.degrees(math.atan2(uy, ux)) + 180) % 360 - 180))
        if max(errs[:2]) > 1e-6 or errs[2] > 1e-9 or errs[3] > 1e-9 or errs[4] > 1e-9:
            fails.append(f"section z = {r['z_m']:.3f}: errors {errs}")
    # a pressure bulge: radial displacement, uniform axial stress
    ur = 0.3e-3
    u2 = np.column_stack([ur * np.cos(th), ur * np.sin(th), np.zeros(len(X))])
    rows2 = tube_bending.sections(snapshot(X, u2, np.full(len(X), 25e6)), length, 0.02)
    defl = max(r["defl_mm"] for r in rows2)
    bend = max(r["bending_MPa"] for r in rows2)
    # The angles are jittered by +-0.02 rad, so the mean radial displacement of a section is not exactly
    # zero: a few um against the 0.3 mm bulge. A uniform stress has no cos / sin part at all.
    if defl > 0.01 or bend > 1e-6:
        fails.append(f"pure bulge: deflection {defl} mm, bending {bend} MPa")
    print(f"{len(rows)} sections: membrane, bending, tension side and deflection exact; pure bulge: max "
          f"deflection {defl:.2e} mm, bending {bend:.2e} MPa")
    for f in fails:
        print("FAIL", f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
