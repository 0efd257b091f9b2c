#!/usr/bin/python3
"""check_chao.py — the reviewed crack numbers of the Chao regression run (tests/regression/chao_regression.sh)
and their tolerances; exits 1 when a number leaves its band.

    check_chao.py --case | --end     print the case or the end time the run uses
    check_chao.py OUT_DIR            check the run in OUT_DIR

The run: cases/chao_2in.toml as shipped (34.6k particles, 180 kPa gas load, thermo-viscoplastic Al, membrane
sigma_1 >= 1.4 sigma_0 with a cohesive law of G_c = 12 kJ/m^2), to its end time 0.4 ms (coarse, and shorter than
the 0.59 ms of the 280k run). What is physics and what is baseline:
  * checked against physics: the first link breaks in the notch ligament between the front's arrival at the
    notch's upstream end and half a breathing period (T = 2 pi R / c_0 = 25 us) later. The 0.29 mm ligament
    carries about three times the wall's hoop stress, 3 p R / h = 420 MPa at p_CJ = 6.2 MPa, above the 385 MPa
    threshold, so it must fail before the first hoop peak; measured at the ligament's upstream end, 9.7 us
    after the front reached it. Both tips stay below the Rayleigh speed (2876 m/s); neither side severs by 0.4 ms.
  * against the experiment (reference_data.md §1c, 2 in): the crack farther from the detonation (downstream)
    branches both ways round the tube. (Ours branches upstream too, where the experiment's crack curved one
    way; that is not asserted, docs/validation.md reports it.)
  * regression baseline: the axial crack lengths past each notch end, 40 mm upstream and 27 mm downstream at
    0.4 ms: the means of an ensemble of three runs of the shipped case whose step differs by 0.01 % (time.safety
    0.8, 0.7999, 0.8001; docs/validation.md, "Regression run"), which gave 32 / 47 / 41 mm upstream and
    28 / 28 / 25 mm downstream. The thread count does not enter (2 threads reproduce the 1-thread run to the last
    digit), so the ensemble measures how far rounding-level detail moves a crack of this chaotic model: the
    tips leave the notch ends at about 0.22 ms, so that is a mean speed of 100-250 m/s, below 0.1 c_R, the range
    of dynamic ductile crack growth; no measured Chao crack speed exists to compare with (reference_data.md §1c:
    NOT FOUND).
Tolerances: +-40 % or two lattice rings (3.16 mm), whichever is larger; that band holds every run of the
ensemble. (The previous baseline, 50.5 / 53.7 mm from the code before mass scaling, failed under the same 0.01 %
change of the step: its upstream crack fell to 28 mm. Mass scaling shortened the downstream crack at 34.6k
particles in every run, from 51-54 to 25-28 mm; docs/validation.md discusses it.)
"""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))

CASE = "chao_2in"
END = "0.4 ms"
RAYLEIGH_M_S = 2876.0
RING_M = 3.16e-3

# Reviewed values (value, tolerance; None: the length band below).
EXPECTED = {
    "upstream_axial_length_m": (40e-3, None),
    "downstream_axial_length_m": (27e-3, None),
}
CJ_SPEED_M_S = 2402.1  # reference_data.md §2, 180 kPa
NOTCH_LENGTH_M = 50.8e-3
BREATHING_PERIOD_S = 25e-6  # 2 pi R / c_0, R = 20.2 mm, c_0 = 5040 m/s


def band(value, tol_rel=0.4, rings=2):
    return max(tol_rel * value, rings * RING_M)


def main(argv):
    if argv and argv[0] == "--case":
        print(CASE)
        return 0
    if argv and argv[0] == "--end":
        print(END)
        return 0
    if not argv:
        print(__doc__)
        return 2
    import chao_metrics

    m = chao_metrics.metrics(argv[0])
    got = {
        "first_break_after_front_s": m["first_break_after_front_s"],
        "upstream_axial_length_m": m["upstream"]["axial_length_m"],
        "downstream_axial_length_m": m["downstream"]["axial_length_m"],
    }
    fails = []
    # The front reaches the notch's upstream end (L/2)/U_CJ before its centre.
    lo = -0.5 * NOTCH_LENGTH_M / CJ_SPEED_M_S
    hi = lo + 0.5 * BREATHING_PERIOD_S
    fb = got.pop("first_break_after_front_s")
    ok = fb is not None and lo <= fb <= hi
    print(f"{'ok  ' if ok else 'FAIL'} first break {fb * 1e6:.1f} us after the front passed the notch centre, "
          f"in [{lo * 1e6:.1f}, {hi * 1e6:.1f}] us (front at the notch's upstream end .. half a breathing period on)")
    if not ok:
        fails.append("first_break_after_front_s")
    for key, (ref, tol) in EXPECTED.items():
        if ref is None:
            continue
        t = tol if tol is not None else band(ref)
        v = got[key]
        ok = v is not None and abs(v - ref) <= t
        print(f"{'ok  ' if ok else 'FAIL'} {key}: {v!r} (reviewed {ref:.4g} +- {t:.3g})")
        if not ok:
            fails.append(key)
    for side in ("upstream", "downstream"):
        s = m[f"tip_speed_{side}_m_s"]
        ok = 0 < s < RAYLEIGH_M_S
        print(f"{'ok  ' if ok else 'FAIL'} {side} mean tip speed {s:.0f} m/s in (0, c_R = {RAYLEIGH_M_S:.0f})")
        if not ok:
            fails.append(f"tip_speed_{side}")
    for side, want in (("downstream", True),):
        ok = m[side]["branched"] == want
        print(f"{'ok  ' if ok else 'FAIL'} {side} crack {'branched' if want else 'not branched'} "
              f"(theta {m[side]['theta_min_deg']:.0f}..{m[side]['theta_max_deg']:.0f} deg from the notch line)")
        if not ok:
            fails.append(f"branched_{side}")
    for side in ("upstream", "downstream"):
        ok = not m[f"severed_{side}"]
        print(f"{'ok  ' if ok else 'FAIL'} not severed {side} at {END}")
        if not ok:
            fails.append(f"severed_{side}")
    print(json.dumps({k: m[k] for k in ("broken_links", "wall_s", "node_steps_per_s")}))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
