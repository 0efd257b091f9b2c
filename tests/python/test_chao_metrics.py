#!/usr/bin/python3
"""The crack numbers of scripts/validation/chao_metrics.py against a crack map drawn by hand, whose numbers are
known exactly (reference_data.md §1c's quantities, defined in chao_metrics.py): on a 0.914 m tube with a 25.4 mm
notch at mid-length, an axial crack along the notch line reaching a_up past the notch's upstream end and a_dn
past its downstream end, a ring branch at the downstream tip over theta in [-90, 90] deg (so that side has
branched, with a 180 deg extent; the upstream side stays at theta = 0, unbranched); and two remote cracks that
touch no notch region: a ring of 270 deg at z = 0.74 m (a beam-bending crack) and a 40 deg patch at z = 5 mm
(an end crack). The axial lengths and extents must come back to the spacing of the drawn points, and the remote
cracks with their links, axial ranges, extents and first breaks, largest first; with --until, the ligaments of
a hand-written ligament_history.csv at that moment (a frame up to one time step late counts as that
moment's) and the severance from its time on.
Usage: test_chao_metrics.py"""
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))
import chao_metrics  # noqa: E402

SPACING = 3.16e-3  # m, in plane: the clustering joins points within two spacings
RESOLVED = """[tube]
inner_radius = "19.75 mm"  # 0.01975 m
wall_thickness = "0.89 mm"  # 0.00089 m
length = "914 mm"  # 0.914 m
[notch]
length = "25.4 mm"  # 0.0254 m
z_center = "457 mm"  # 0.457 m
theta = "0 deg"  # 0 rad
[particles]
spacing = "3.16 mm"  # 0.00316 m
"""


def line_z(z0, z1, theta_deg, t):
    z = np.arange(z0, z1 + 1e-12, 1e-3)
    return [(zz, theta_deg, t) for zz in z]


def arc(z, th0_deg, th1_deg, t):
    return [(z, th % 360.0, t) for th in np.arange(th0_deg, th1_deg + 1e-9, 2.0)]


def until_mismatches(out, cases, label):
    """The --until cases (t, (ligament up, ligament down, severed up)) that chao_metrics gets wrong."""
    bad = []
    for t, want in cases:
        g = chao_metrics.metrics(out, until_s=t)
        got = (g["ligament_upstream"], g["ligament_downstream"], g["severed_upstream"])
        if got != want:
            bad.append(f"--until {t}{label}: ligaments up / down, severed up {got}, expected {want}")
    return bad


def main():
    a_up, a_dn = 0.030, 0.050
    zc, ln = 0.457, 0.0254
    z0, z1 = zc - 0.5 * ln, zc + 0.5 * ln
    links = line_z(z0 - a_up, z1 + a_dn, 0.0, 2.0e-4) + arc(z1 + a_dn, -90.0, 90.0, 3.0e-4)
    ring = arc(0.740, 0.0, 270.0, 1.1e-3)
    end = arc(0.005, 10.0, 50.0, 1.7e-3)
    links += ring + end
    fails = []
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)
        (out / "resolved.toml").write_text(RESOLVED)
        (out / "summary.json").write_text(json.dumps({"case": "synthetic", "nodes": 1000, "fracture": {}}))
        rows = "\n".join(f"{z:.9f},{th:.6f},0.0202,{t:.9e}" for z, th, t in links)
        (out / "crack_map.csv").write_text("z_m,theta_deg,r_m,time_s\n" + rows + "\n")
        m = chao_metrics.metrics(out)
        tol_z, tol_deg = 1.0e-3, 2.0  # the spacing of the drawn points
        up, dn = m["upstream"], m["downstream"]
        checks = [
            ("upstream axial length", up["axial_length_m"], a_up, tol_z),
            ("downstream axial length", dn["axial_length_m"], a_dn, tol_z),
            ("upstream extent", up["circumferential_extent_deg"], 0.0, tol_deg),
            ("downstream extent", dn["circumferential_extent_deg"], 180.0, tol_deg),
        ]
        if up["branched"] or not dn["branched"]:
            fails.append(f"branched up / down {up['branched']} / {dn['branched']}, expected no / yes")
        remote = m["remote_cracks"]
        if len(remote) != 2:
            fails.append(f"{len(remote)} remote cracks, expected 2 (the ring at 0.74 m and the end patch)")
        else:
            r, e = remote
            checks += [
                ("ring links", r["links"], len(ring), 0),
                ("ring z", r["z_min_m"], 0.740, 1e-9),
                ("ring extent", r["circumferential_extent_deg"], 270.0, tol_deg),
                ("ring first break", r["first_break_s"], 1.1e-3, 1e-12),
                ("end patch links", e["links"], len(end), 0),
                ("end patch extent", e["circumferential_extent_deg"], 40.0, tol_deg),
                ("end patch first break", e["first_break_s"], 1.7e-3, 1e-12),
            ]
        # with --until before the remote cracks broke, none is listed
        early = chao_metrics.metrics(out, until_s=1.0e-3)
        if early["remote_cracks"]:
            fails.append(f"{len(early['remote_cracks'])} remote cracks by 1.0 ms, expected none")
        # --until reads the ligaments of its moment from ligament_history.csv (the last frame at or before it)
        # and counts a side severed only from its severance time on.
        (out / "summary.json").write_text(json.dumps({"case": "synthetic", "nodes": 1000, "fracture": {
            "severed_upstream": True, "severed_upstream_time_s": 1.5e-3, "severed_downstream": False,
            "ligament_particles_upstream": 0, "ligament_particles_downstream": 40,
            "ligament_unbroken_particles_upstream": 0, "ligament_unbroken_particles_downstream": 30,
            "ligament_intact_particles_upstream": 288, "ligament_intact_particles_downstream": 288}}))
        (out / "ligament_history.csv").write_text(
            "time_s,ligament_upstream,ligament_downstream\n0,288,288\n1e-3,120,200\n1.5e-3,0,90\n2e-3,0,40\n")
        fails += until_mismatches(out, ((1.2e-3, (120, 200, False)), (1.5e-3, (0, 90, True)), (3e-3, (0, 40, True))),
                                  "")
        g = chao_metrics.metrics(out)
        if (g["ligament_upstream"], g["ligament_downstream"], g["ligament_unbroken_downstream"]) != (0, 40, 30):
            fails.append("without --until the ligaments are not the summary's")
        # A frame is written at the first step at or past its time: with dt_s = 50 ns the frame at
        # 1e-3 + 30 ns is the frame of 1e-3 (one step late), the one at 1.5e-3 + 80 ns is not (two steps late).
        sm = json.loads((out / "summary.json").read_text())
        sm["dt_s"] = 5.0e-8
        sm["fracture"]["severed_upstream_time_s"] = 1.5e-3 + 8.0e-8
        (out / "summary.json").write_text(json.dumps(sm))
        (out / "ligament_history.csv").write_text(
            "time_s,ligament_upstream,ligament_downstream\n0,288,288\n1.00003e-3,120,200\n1.50008e-3,0,90\n")
        fails += until_mismatches(out, ((1e-3, (120, 200, False)), (1.5e-3, (120, 200, False)),
                                        (1.5001e-3, (0, 90, True))), " with frames a step late")
    for name, got, want, tol in checks:
        ok = abs(got - want) <= tol
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {got:.6g} (expected {want:.6g} +- {tol:g})")
        if not ok:
            fails.append(name)
    for f in fails:
        print("FAIL", f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
