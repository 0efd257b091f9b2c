#!/usr/bin/python3
"""The column patterns of scripts/validation/wall_mode.py on a wall whose answers are known: five columns of
three layers at radius 20 mm, one of them on the θ = ±π seam (its members' θ either side of it), every position
rounded to float32 as the VTU snapshot stores it. Each member is given a wall-normal Cauchy stress by layer,
plus shear and an in-plane stress that must not count, under one deformation F = c R (I + γ e_t⊗N), a rotation
after a shear of the reference radial direction N into the tangent e_t: F⁻ᵀN is then not along F N, so using
the wrong normal shows. The column whose middle member is below the limit and the one with an eroded member must
be left out; the others must come back with their σ_nn by layer exactly (to 100 Pa: the float32 positions turn
N by ~6e-8 rad, which moves σ_nn by that times the 0.1 GPa shear), in the order inner, middle,
outer whatever the particles' order, with ln J = ln det F and weights r; the weighted column mean of the mode
pattern (1, −2, 1)-like must be what Σ r σ / Σ r gives by hand. The ln J mode amplitude must be blind to
a + b r (1e-12), equal (2/3)(g₁ − (g₀ + g₂)/2) for equal weights and spacing, and come back per column as built.
The run-folder scripts' command line
(script_args.py): a folder without a checkpoint or history.csv, an unknown option, a bad number and no folder at
all each exit 2 naming what is wrong.
Usage: test_wall_mode.py"""
import subprocess
import sys
import tempfile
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
    # (θ of each layer inner..outer, z, σ_nn by layer, all live)
    cols = [((0.3,) * 3, 0.010, [-0.3e9, 0.65e9, -0.4e9], True),
            ((1.1,) * 3, 0.020, [0.2e9, -0.5e9, 0.25e9], True),
            ((2.0,) * 3, 0.030, [0.1e9, 0.2e9, 0.1e9], True),        # middle below the limit
            ((2.9,) * 3, 0.040, [-0.6e9, 1.0e9, -0.5e9], False),     # outer member eroded
            ((np.pi - 1e-9, -np.pi + 1e-9, np.pi - 2e-9), 0.700000013, [-0.2e9, 0.9e9, -0.6e9], True)]
    X, layer, live, sig, F = [], [], [], [], []
    for thetas, z, s_by_layer, alive in cols:
        for L in (2, 0, 1):  # members out of order
            theta, r = thetas[L], 0.0196 + 0.0003 * L
            X.append([r * np.cos(theta), r * np.sin(theta), z])
            layer.append(L)
            live.append(alive or L != 2)
            N = np.array([np.cos(theta), np.sin(theta), 0.0])
            et = np.array([-np.sin(theta), np.cos(theta), 0.0])
            Fk = 1.004 * rot([0.2, 0.1, 1.0], 0.4) @ (np.eye(3) + 0.3 * np.outer(et, N))
            n = np.linalg.solve(Fk.T, N)
            n /= np.linalg.norm(n)
            t = np.cross(n, [0, 0, 1.0])
            t /= np.linalg.norm(t)
            # σ_nn n⊗n, a shear in the plane of n and t, and an in-plane stress along t: only the first is σ_nn
            sig.append(s_by_layer[L] * np.outer(n, n) + 0.1e9 * (np.outer(t, n) + np.outer(n, t)) +
                       0.05e9 * np.outer(t, t))
            F.append(Fk)
    X = np.array(X, dtype=np.float32).astype(np.float64)
    layer, live, sig, F = np.array(layer), np.array(live), np.array(sig), np.array(F)
    sm = np.trace(sig, axis1=1, axis2=2) / 3
    bad = live & (np.abs(sm) > 0.1e9)
    lnJ = np.log(np.linalg.det(F))
    snn, lj, w = wall_mode.column_patterns(X, layer, live, bad, F, sig, lnJ)
    want = [c[2] for c in cols if c[3] and abs(c[2][1] / 3 + 0.05e9 / 3) > 0.1e9]
    if len(snn) != len(want):
        fails.append(f"{len(snn)} columns, want {len(want)}")
    else:
        got = sorted(map(tuple, snn))
        for g, wv in zip(got, sorted(map(tuple, want))):
            if np.max(np.abs(np.array(g) - np.array(wv))) > 100.0:
                fails.append(f"sigma_nn {g}, want {wv}")
        if np.max(np.abs(lj - np.log(np.linalg.det(F[0])))) > 1e-12:
            fails.append(f"ln J {lj}")
        r_by_layer = 0.0196 + 0.0003 * np.arange(3)
        if np.max(np.abs(w - r_by_layer)) > 1e-8:
            fails.append(f"weights {w}")
        k = [tuple(g) for g in snn].index(min(map(tuple, snn), key=lambda g: -g[1]))  # the seam column (0.9 GPa)
        by_hand = (r_by_layer * np.array([-0.2e9, 0.9e9, -0.6e9])).sum() / r_by_layer.sum()
        if abs(wall_mode.weighted_mean(snn, w)[k] - by_hand) > 100.0:
            fails.append(f"weighted column mean {wall_mode.weighted_mean(snn, w)[k]}, by hand {by_hand}")
    # The ln J mode (mode_residual): blind to a + b r exactly, (2/3)(g_1 − (g_0 + g_2)/2) for equal weights and
    # spacing by hand, and kinematic_mode finds each built-in amplitude in its column, members out of order.
    rng = np.random.default_rng(7)
    rr = 0.0196 + 0.0003 * np.arange(3) + 1e-6 * rng.standard_normal((50, 3))
    lin = rng.standard_normal((50, 1)) + rng.standard_normal((50, 1)) * rr
    if np.max(np.abs(wall_mode.mode_residual(lin, rr, rr))) > 1e-12:
        fails.append(f"mode of a + b r: {np.max(np.abs(wall_mode.mode_residual(lin, rr, rr)))}")
    g = rng.standard_normal((50, 3))
    if np.max(np.abs(wall_mode.mode_residual(g + lin, rr, rr) - wall_mode.mode_residual(g, rr, rr))) > 1e-12:
        fails.append("mode_residual changes when a + b r is added")
    eq = wall_mode.mode_residual(g, np.tile(np.arange(3.0), (50, 1)), np.ones((50, 3)))
    if np.max(np.abs(eq - (2 / 3) * (g[:, 1] - 0.5 * (g[:, 0] + g[:, 2])))) > 1e-12:
        fails.append("equal weights: not (2/3)(g1 - (g0 + g2)/2)")
    r_all = np.hypot(X[:, 0], X[:, 1])
    amp = {k: 0.01 * (k + 1) for k in range(len(cols))}  # column k's built-in amplitude on its middle member
    lnJ_k = np.array([1e-3 + 0.5 * r_all[i] + (amp[i // 3] if layer[i] == 1 else 0.0) for i in range(len(X))])
    cracked = np.array([i // 3 == 1 for i in range(len(X))])
    mode, in_crack = wall_mode.kinematic_mode(X, layer, live, lnJ_k, cracked)
    ref = []
    for k in range(len(cols)):
        if not cols[k][3]:
            continue
        r_k = r_all[3 * k:3 * k + 3][np.argsort(layer[3 * k:3 * k + 3])][None, :]  # inner .. outer
        ref.append(wall_mode.mode_residual(np.array([[0.0, amp[k], 0.0]]), r_k, r_k)[0])
    if sorted(np.round(mode, 12)) != sorted(np.round(ref, 12)) or int(in_crack.sum()) != 1:
        fails.append(f"kinematic_mode {mode} (cracked {in_crack}), want {ref}")

    # The command line of the run-folder scripts (script_args.py): bad input is exit 2 and names what is wrong.
    here = Path(__file__).resolve().parents[2] / "scripts" / "validation"
    with tempfile.TemporaryDirectory() as d:
        for script, args, names in (("wall_mode.py", [d], "checkpoint"), ("wall_mode.py", [d, "--bogus"], "--bogus"),
                                    ("mean_stress.py", [d, "--times", "1,x"], "--times"),
                                    ("energy_budget.py", [d], "history.csv"), ("energy_budget.py", [], "OUT_DIR")):
            p = subprocess.run([sys.executable, str(here / script)] + args, capture_output=True, text=True)
            if p.returncode != 2 or names not in p.stderr:
                fails.append(f"{script} {args[1:]}: exit {p.returncode}, stderr {p.stderr.strip()[-120:]!r}")
    if fails:
        print("FAIL:\n  " + "\n  ".join(fails))
        sys.exit(1)
    print(f"wall_mode: {len(snn)} columns (one across the seam) with their sigma_nn by layer as built")


if __name__ == "__main__":
    main()
