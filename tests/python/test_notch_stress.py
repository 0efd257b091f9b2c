#!/usr/bin/python3
"""scripts/validation/notch_stress.py on synthetic snapshots written by hand: a notched tube of three layers
whose ligament (the inner particles on the notch line, within the notch) carries a hoop stress s_lig, the rest
of the wall s_wall, and one far-wall particle 150 mm beyond the notch end s_far. The ligament's σ1 must come back
as s_lig exactly (the hoop direction at θ = 0 is y), the far wall's as s_far; initiation() must take the peak of
the snapshots before the first one with damage > 0 and divide it by the threshold, take every snapshot when
none cracked, and say when no damage field was written; the peak particle's σ_eq must be σ1 in uniaxial hoop
tension and (√3/2) σ1 with half of it axially, and flow_state() must give g(ε_p), σ_eq / g and the power law's
rate exactly (none below g, none without a law); bad options and a run without a threshold exit 2.
Usage: test_notch_stress.py"""
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "validation" / "notch_stress.py"
sys.path.insert(0, str(SCRIPT.parent))
import notch_stress as ns  # noqa: E402

ZC, HALF, SPACING = 0.457, 0.0127, 2.24e-3
RADII = (0.01990, 0.02020, 0.02049)


def snapshot(s_lig, s_wall, s_far, damage=None, lig_axial=0.0):
    """Points of a notched tube (the notch's outer layers removed) with hoop stress per region, and an axial
    stress lig_axial × s_lig in the ligament."""
    n_theta = 56
    pts, hoop, axial = [], [], []
    for iz in range(-12, 13):
        z = ZC + (iz + 0.5) * SPACING
        for it in range(n_theta):
            th = 2 * math.pi * it / n_theta
            for k, r in enumerate(RADII):
                in_notch = it == 0 and abs(z - ZC) < HALF
                if in_notch and k > 0:
                    continue  # the slot removes the outer two layers
                pts.append((r * math.cos(th), r * math.sin(th), z))
                hoop.append(s_lig if in_notch else s_wall)
                axial.append(lig_axial * s_lig if in_notch else 0.0)
    pts.append((RADII[1], 0.0, ZC + HALF + 0.15))  # far wall
    hoop.append(s_far)
    axial.append(0.0)
    X = np.array(pts)
    th = np.arctan2(X[:, 1], X[:, 0])
    s = np.sin(th)
    c = np.cos(th)
    h = np.array(hoop)
    stress = np.column_stack([h * s * s, h * c * c, np.array(axial), -h * s * c, 0 * h, 0 * h])
    fields = {"displacement": np.zeros_like(X), "stress": stress, "plastic_strain": np.full((len(X), 1), 0.01)}
    if damage is not None:
        fields["damage"] = np.full((len(X), 1), damage)
    return {"points": X, "fields": fields}


def main():
    fails = []

    def check(name, got, want, tol=1e-9):
        ok = (got is None and want is None) or (
            got is not None and want is not None and abs(got - want) <= tol * max(1.0, abs(want)))
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {got!r} (expected {want!r})")
        if not ok:
            fails.append(name)

    row = ns.snapshot_row(1e-4, snapshot(400e6, 150e6, 220e6, 0.0), ZC, HALF, 0.02)
    check("ligament sigma_1 is its hoop stress", row[3], 400e6, 1e-9)
    check("near-notch sigma_1 (the ligament is the largest)", row[1], 400e6, 1e-9)
    check("far-wall sigma_1", row[5], 220e6, 1e-9)
    check("ligament plastic strain", row[4], 0.01)
    check("damage max", row[6], 0.0)

    threshold = 385e6
    hist = [ns.snapshot_row(t, snapshot(sl, 150e6, 200e6, d), ZC, HALF, 0.02)
            for t, sl, d in ((0.0, 0.0, 0.0), (5e-6, 300e6, 0.0), (10e-6, 370e6, 0.0), (15e-6, 360e6, 0.0),
                             (20e-6, 500e6, 0.4), (25e-6, 600e6, 0.5))]
    r = ns.initiation(hist, threshold)
    check("peak before the first crack", r["peak_Pa"], 370e6, 1e-9)
    check("its time", r["peak_t_s"], 10e-6)
    check("margin = peak / threshold", r["margin"], 370.0 / 385.0, 1e-9)
    check("first cracked snapshot", r["first_crack_t_s"], 20e-6)
    none = [h[:6] + (0.0,) + h[7:] for h in hist]
    r = ns.initiation(none, threshold)
    check("no crack: the peak of every snapshot", r["peak_Pa"], 600e6, 1e-9)
    check("no crack: first crack None", r["first_crack_t_s"], None)
    r = ns.initiation([h[:6] + (float("nan"),) + h[7:] for h in hist], threshold)
    check("no damage field: first crack nan", 1.0 if math.isnan(r["first_crack_t_s"]) else 0.0, 1.0)
    check("no damage field: the peak of every snapshot", r["peak_Pa"], 600e6, 1e-9)

    # the peak's place on the flow surface: uniaxial hoop tension has sigma_1 = sigma_eq; hoop with half of it
    # axially (plane strain of an incompressible flow) has sigma_eq = (sqrt(3)/2) sigma_1
    row = ns.snapshot_row(1e-4, snapshot(400e6, 150e6, 220e6, 0.0), ZC, HALF, 0.02)
    check("uniaxial hoop: sigma_eq of the peak particle", row[7], 400e6, 1e-9)
    check("its plastic strain", row[8], 0.01)
    row = ns.snapshot_row(1e-4, snapshot(400e6, 150e6, 220e6, 0.0, lig_axial=0.5), ZC, HALF, 0.02)
    check("plane strain: sigma_eq = sqrt(3)/2 sigma_1", row[7], math.sqrt(3) / 2 * 400e6, 1e-9)
    law = {"s0": 275e6, "eps0": 1e-3, "N": 0.07, "m": 100.0, "rate0": 1e-3}
    f = ns.flow_state(ns.initiation([row], threshold), law)
    g = 275e6 * 11.0 ** 0.07  # (1 + 0.01 / 0.001)^N
    check("sigma_1 / sigma_eq = 2/sqrt(3)", f["s1_over_seq"], 2 / math.sqrt(3), 1e-9)
    check("g at the particle's plastic strain", f["g_Pa"], g, 1e-12)
    check("sigma_eq / g", f["seq_over_g"], math.sqrt(3) / 2 * 400e6 / g, 1e-12)
    check("the power law's rate", f["rate_1_s"], 1e-3 * (math.sqrt(3) / 2 * 400e6 / g) ** 100, 1e-9)
    f = ns.flow_state(ns.initiation([ns.snapshot_row(0.0, snapshot(300e6, 1e6, 1e6, 0.0), ZC, HALF, 0.02)],
                                    threshold), law)
    check("below g: no rate", f["rate_1_s"], None)
    check("no law: no flow state", ns.flow_state(r, None), None)

    with tempfile.TemporaryDirectory() as tmp:
        run = Path(tmp) / "run"
        run.mkdir()
        (run / "particles.pvd").write_text("<VTKFile/>\n")
        for args, what in ((["--initiation", str(run)], "a run without resolved.toml's threshold"),
                           ([str(Path(tmp) / "missing")], "a folder without particles.pvd"),
                           (["--window", "0", str(run)], "--window 0"),
                           (["--bogus", str(run)], "an unknown option")):
            p = subprocess.run([sys.executable, str(SCRIPT)] + args, capture_output=True, text=True)
            check(f"{what} exits 2", p.returncode, 2)
            if p.returncode == 2 and not p.stderr.strip():
                fails.append(f"{what}: no message")
    if fails:
        print(f"{len(fails)} check(s) failed: {', '.join(fails)}")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
