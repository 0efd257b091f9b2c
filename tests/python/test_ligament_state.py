#!/usr/bin/python3
"""scripts/validation/ligament_state.py on a synthetic tube whose stresses are written by hand: three layers of
particles round a tube, each column carrying a hoop membrane stress m plus a bending part ±b across the wall
and an axial stress a. The column average (weighted by the layers' radii, as their volumes are) must give
σ1 = max(m + b (r_out − r_in)/Σr, a) exactly, the particle's own stress m + b on the outer layer; σ_zz and
σ_θθ must come back in the tube's own directions at every angle; the reference positions of ligament.csv must
match their particles (and a position off the lattice none); bad options exit 2.
Usage: test_ligament_state.py"""
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "validation" / "ligament_state.py"
sys.path.insert(0, str(SCRIPT.parent))
import ligament_state as ls  # noqa: E402


def tube(n_theta=36, n_z=20, spacing=3.5e-3, radii=(0.0198, 0.0202, 0.0206)):
    th, z, r, layer = [], [], [], []
    for iz in range(n_z):
        for it in range(n_theta):
            for k, rr in enumerate(radii):
                th.append(2 * math.pi * it / n_theta)
                z.append((iz + 0.5) * spacing)
                r.append(rr)
                layer.append(k)
    th, z, r, layer = map(np.array, (th, z, r, layer))
    X = np.column_stack([r * np.cos(th), r * np.sin(th), z])
    return X, th, z, r, layer


def voigt(th, s_tt, s_zz):
    """Cartesian Voigt (xx yy zz xy yz xz) of s_tt e_t e_t + s_zz e_z e_z, e_t = (−sin θ, cos θ, 0)."""
    s, c = np.sin(th), np.cos(th)
    return np.column_stack([s_tt * s * s, s_tt * c * c, s_zz, -s_tt * s * c, 0 * s, 0 * s])


def main():
    fails = []

    def check(name, got, want, tol=1e-9):
        ok = abs(got - want) <= tol * max(1.0, abs(want))
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {got!r} (expected {want!r})")
        if not ok:
            fails.append(name)

    spacing = 3.5e-3
    radii = (0.0198, 0.0202, 0.0206)
    X, th, z, r, layer = tube(spacing=spacing, radii=radii)
    m, b, a = 200e6, 150e6, 120e6
    s_tt = m + b * (layer - 1)  # inner −b, middle 0, outer +b
    s_zz = np.full(len(X), a)
    # downstream ring: axial tension above the hoop, so a ring crack is what it would open
    down = z > 15 * spacing
    s_zz[down] = 330e6
    u = np.zeros_like(X)
    u[:, 0] = 1e-4  # a rigid shift: reference positions are points − displacement
    snap = {"points": X + u, "fields": {"displacement": u, "stress": voigt(th, s_tt, s_zz),
                                        "plastic_strain": (0.01 * layer)[:, None],
                                        "temperature": (295 + 10 * layer)[:, None]}}
    ring_up = np.flatnonzero(np.isclose(z, 5.5 * spacing))
    ring_down = np.flatnonzero(np.isclose(z, 17.5 * spacing))
    threshold = 385e6
    res = ls.state(snap, {-1: ring_up, 1: ring_down}, threshold, True, spacing)
    hoop_avg = m + b * (radii[2] - radii[0]) / sum(radii)
    check("upstream column sigma_1 / threshold", res[-1]["ratio_max"], hoop_avg / threshold)
    check("upstream median the same (every column alike)", res[-1]["ratio_median"], hoop_avg / threshold)
    check("upstream sigma_tt median", res[-1]["stt_median_Pa"], hoop_avg, 1e-9)
    check("upstream sigma_zz median", res[-1]["szz_median_Pa"], a, 1e-9)
    check("downstream sigma_1 is the axial stress", res[1]["ratio_max"], 330e6 / threshold)
    check("plastic strain max (outer layer)", res[-1]["ep_max"], 0.02)
    check("plastic strain median (middle layer)", res[-1]["ep_median"], 0.01)
    check("temperature max", res[-1]["T_max_K"], 315.0)
    check("particles counted", res[-1]["n"], len(ring_up))
    own = ls.state(snap, {-1: ring_up, 1: ring_down}, threshold, False, spacing)
    check("particle mode: the outer layer's own hoop stress", own[-1]["ratio_max"], (m + b) / threshold)

    # ligament.csv positions back to their particles; one off the lattice matches nothing
    pick = ring_up[[0, 7, 50]]
    got = ls.match(X, z[pick], np.degrees(th[pick]), r[pick], 0.3 * spacing)
    check("matched particles", float(np.sum(got == pick)), 3.0)
    off = ls.match(X, np.array([5.5 * spacing + 0.5 * spacing]), np.array([5.0]), np.array([0.0202]),
                   0.3 * spacing)
    check("a position off the lattice matches none", float(off[0]), -1.0)

    with tempfile.TemporaryDirectory() as d:
        p = subprocess.run([sys.executable, str(SCRIPT), d], capture_output=True, text=True)
        check("a folder without ligament.csv: exit 2", p.returncode, 2)
        check("... naming the file", float("ligament.csv" in p.stderr), 1.0)
        p = subprocess.run([sys.executable, str(SCRIPT), d, "--bogus"], capture_output=True, text=True)
        check("an unknown option: exit 2", p.returncode, 2)
        p = subprocess.run([sys.executable, str(SCRIPT), d, "--at"], capture_output=True, text=True)
        check("--at without a time: exit 2", p.returncode, 2)

    if fails:
        print(f"{len(fails)} check(s) failed: {', '.join(fails)}")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
