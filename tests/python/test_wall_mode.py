#!/usr/bin/python3
"""The column patterns of scripts/validation/wall_mode.py on a wall whose answers are known: four columns of
three layers at radius 20 mm, each given a wall-normal Cauchy stress by layer and turned as a rigid body (a
rotation about the tube's axis and a tilt, so that the deformed normal F⁻ᵀN is not the reference radius) with a
uniform dilation J = 1.01. The column whose middle member is below the limit, and the one with an eroded
member, must be left out; the other two must come back with their σ_nn by layer exactly (to 1e-6 Pa) and their
ln J = ln 1.01, and their order (inner, middle, outer) whatever the particles' order.
Usage: test_wall_mode.py"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))
import wall_mode  # noqa: E402


def rot(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def main():
    fails = []
    cols = [(0.3, 0.010, [-0.3e9, 0.65e9, -0.4e9], True), (1.1, 0.020, [0.2e9, -0.5e9, 0.25e9], True),
            (2.0, 0.030, [0.1e9, 0.2e9, 0.1e9], True), (2.9, 0.040, [-0.6e9, 1.0e9, -0.5e9], False)]
    X, layer, live, snn_want, sig, F = [], [], [], [], [], []
    R = rot([0.2, 0.1, 1.0], 0.4)
    Fk = 1.01 ** (1 / 3) * R
    for theta, z, s_by_layer, alive in cols:
        for L in (2, 0, 1):  # members out of order
            r = 0.0196 + 0.0003 * L
            X.append([r * np.cos(theta), r * np.sin(theta), z])
            layer.append(L)
            live.append(alive or L != 2)
            N = np.array([np.cos(theta), np.sin(theta), 0.0])
            n = np.linalg.solve(Fk.T, N)
            n /= np.linalg.norm(n)
            # σ = s n⊗n plus a shear in the plane normal to n (it must not count in σ_nn)
            t = np.cross(n, [0, 0, 1.0])
            t /= np.linalg.norm(t)
            sig.append(s_by_layer[L] * np.outer(n, n) + 0.1e9 * (np.outer(t, n) + np.outer(n, t)) +
                       0.05e9 * np.outer(t, t))
            F.append(Fk)
    X, layer, live, sig, F = np.array(X), np.array(layer), np.array(live), np.array(sig), np.array(F)
    sm = np.trace(sig, axis1=1, axis2=2) / 3
    bad = live & (np.abs(sm) > 0.1e9)
    lnJ = np.log(np.linalg.det(F))
    snn, lj = wall_mode.column_patterns(X, layer, live, bad, F, sig, lnJ)
    want = [c[2] for c in cols if c[3] and abs(c[2][1] / 3 + 0.05e9 / 3) > 0.1e9]
    if len(snn) != len(want):
        fails.append(f"{len(snn)} columns, want {len(want)}")
    else:
        got = sorted(map(tuple, snn))
        for g, w in zip(got, sorted(map(tuple, want))):
            if np.max(np.abs(np.array(g) - np.array(w))) > 1e-6:
                fails.append(f"sigma_nn {g}, want {w}")
        if np.max(np.abs(lj - np.log(1.01))) > 1e-12:
            fails.append(f"ln J {lj}")
    if fails:
        print("FAIL:\n  " + "\n  ".join(fails))
        sys.exit(1)
    print(f"wall_mode: {len(snn)} columns with their sigma_nn by layer as built")


if __name__ == "__main__":
    main()
