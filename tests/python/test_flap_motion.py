#!/usr/bin/python3
"""The figures of scripts/validation/flap_motion.py against a snapshot and a pressure history whose answers
are known exactly: a ring of particles round a tube, a block of them (the "flap") moved radially outward by
known amounts at a known speed, the rest at rest or barely moving; the kinetic-energy share near the notch,
the fraction moved, the largest outward displacement and the speeds must come back exactly, a particle whose
mass_ratio is 3 must weigh three times, and a rigid axial shift (no radial motion) must count as not moved.
The free-flap speed ∫p dt/(ρh) of a piecewise-linear p(t), integrated from a time between samples, must equal
the area of the trapezoids by hand.
Usage: test_flap_motion.py"""
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))
import flap_motion  # noqa: E402


def ring(n_theta=36, n_z=50, length=0.5, r=0.0202):
    th = np.tile(np.linspace(0, 2 * math.pi, n_theta, endpoint=False), n_z)
    z = np.repeat((np.arange(n_z) + 0.5) * length / n_z, n_theta)
    return np.column_stack([r * np.cos(th), r * np.sin(th), z]), th, z


def main():
    fails = []

    def check(what, got, want, tol):
        if not abs(got - want) <= tol:
            fails.append(f"{what}: got {got}, want {want} (tolerance {tol})")

    X, th, z = ring()
    n = len(X)
    zc = 0.25
    u = np.zeros((n, 3))
    v = np.zeros((n, 3))
    w = np.ones(n)
    # the flap: within 20 mm of the notch centre and 30 deg of the notch line, moved out 25 + (index) mm
    flap = (np.abs(z - zc) < 0.02) & (np.abs((th + math.pi) % (2 * math.pi) - math.pi) < math.radians(30))
    k = np.flatnonzero(flap)
    d_out = 0.025 + 0.001 * np.arange(len(k))
    radial = np.column_stack([np.cos(th[k]), np.sin(th[k]), np.zeros(len(k))])
    u[k] = radial * d_out[:, None]
    v[k] = radial * 300.0
    v[k[0]] = radial[0] * 500.0  # the fastest
    # far from the notch, slow vibration; one heavy particle (mass_ratio 3)
    far = np.flatnonzero(np.abs(z - zc) > 0.1)
    v[far, 2] = 10.0
    w[far[0]] = 3.0
    # a rigid axial shift of a band near the notch that moves nothing radially
    band = np.flatnonzero((np.abs(z - zc) < 0.05) & ~flap)
    u[band, 2] = 0.03
    snap = {"points": X + u, "fields": {"displacement": u, "velocity": v, "mass_ratio": w[:, None]}}
    fig = flap_motion.snapshot_figures(snap, zc, 0.06, 0.02)

    speed2 = (v**2).sum(axis=1)
    ke = w * speed2
    near = np.abs(z - zc) < 0.06  # reference z; the axially shifted band stays "near" by its reference
    check("KE share near the notch", fig["ke_share_near"], ke[near].sum() / ke.sum(), 1e-12)
    # by hand: near = the flap (len(k)-1 at 300 m/s, one at 500 m/s); far: 10 m/s each, one weighing 3
    n_far = len(far)
    by_hand = ((len(k) - 1) * 300.0**2 + 500.0**2) / ((len(k) - 1) * 300.0**2 + 500.0**2 + (n_far + 2) * 10.0**2)
    check("KE share by hand (mass_ratio 3 weighs thrice)", fig["ke_share_near"], by_hand, 1e-12)
    check("fraction moved out > 20 mm", fig["moved_fraction"], len(k) / n, 1e-15)
    check("largest outward displacement", fig["max_outward_m"], d_out.max(), 1e-12)
    check("median speed of the moved", fig["median_speed_moved_m_s"], 300.0, 1e-9)
    check("largest speed", fig["max_speed_m_s"], 500.0, 1e-9)
    if len(k) < 5:
        fails.append(f"the synthetic flap has only {len(k)} particles")

    # p(t): 0 until 0.1 ms, up to 6 MPa at 0.2 ms, down to 2 MPa at 0.4 ms, flat to 0.6 ms (samples every 0.1 ms)
    t = np.array([0.0, 1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 6e-4])
    p = np.array([0.0, 0.0, 6e6, 4e6, 2e6, 2e6, 2e6])
    rho, h = 2719.0, 0.89e-3
    # from 0.15 ms (p = 3 MPa) to 0.55 ms: 0.05 ms of (3+6)/2, then (6+4)/2, (4+2)/2 over 0.1 ms each,
    # then 2 MPa for 0.15 ms
    area = 0.05e-3 * 4.5e6 + 0.1e-3 * 5e6 + 0.1e-3 * 3e6 + 0.15e-3 * 2e6
    check("free-flap speed", flap_motion.free_flap_speed(t, p, 1.5e-4, 5.5e-4, rho, h), area / (rho * h), 1e-9)
    check("free-flap speed before the opening", flap_motion.free_flap_speed(t, p, 3e-4, 2e-4, rho, h), 0.0, 0.0)

    if fails:
        print("FAIL\n  " + "\n  ".join(fails))
        return 1
    print(f"flap_motion: all checks passed (flap of {len(k)} particles, free-flap speed {area / (rho * h):.1f} m/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
