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
    turns round the tube, to at least 45 deg of arc. (The experiment's branched both ways; ours did in 12 of the
    14 ensemble runs below, and in only 4 of 7 with the session-10 code, so branching is reported, not asserted.)
  * regression baseline, a stated chaos band: the axial crack lengths past each notch end at 0.4 ms must lie
    within the range of an ensemble of fourteen runs of the shipped case whose step differs by at most 0.09 %
    (time.safety 0.7993 ... 0.8006; docs/validation.md, "Session 43"), widened by two lattice rings (3.16 mm)
    each way. Drawn in session 43 with the mixed tie law (fracture.cohesive_unloading = "mixed", the default
    since then; docs/theory.md §6b), the physics of 301b8cd (its first seven in session 42, the rest in 43):
    upstream / downstream in mm
      safety 0.8 (the shipped deck) 33.1 / 75.8;  0.7999 47.3 / 44.2;  0.8001 42.6 / 44.2;  0.7998 50.5 / 56.8;
      0.8002 36.3 / 41.0;  0.7997 47.3 / 61.6;  0.8003 22.0 / 25.2;  0.7996 48.9 / 60.0;  0.8004 44.2 / 47.3;
      0.7995 37.9 / 63.2;  0.8005 47.3 / 17.3;  0.7994 56.8 / 56.8;  0.8006 50.5 / 44.2;  0.7993 44.2 / 60.0
    All 14 turn their downstream crack past 45 deg (50-167 deg; 12 branch both ways), none has a source tie.
    A 0.01 % change of the step is far below any physical or discretisation effect, so the spread is how far
    rounding-level detail moves a crack of this model at 34.6k particles, and a tighter band would test
    rounding. On the same machine the branch law's fourteen give upstream 43.2 +- 9.5 (18.9-56.8) mm and
    downstream 42.9 +- 12.4 (18.9-60.0) mm, the bounded law's (the default of sessions 40-42, its band
    34.7-64.7 / 23.6-112.2 mm) 50.1 +- 9.1 and 66.4 +- 26.7 mm, and the mixed law's 43.5 +- 8.8 and
    49.8 +- 15.5 mm: with the branch law within the chaos (+0.3 / +6.9 mm, 0.1 / 1.3 standard errors), shorter
    than the bounded law's by 6.6 / 16.6 mm (1.9 / 2.0 standard errors; scripts/validation/crack_ensemble.py).
    All fourteen branch members lie inside this band; five of the fourteen bounded ones do not (downstream
    86.9-112.2 mm; upstream one clearly, 64.7 mm, one at the edge, 63.2 against 63.15), so the band is not
    the bounded law's, but the shipped member with the bounded law (53.7 / 60.0 mm) lies inside it: the law
    the run used is checked from its resolved.toml instead (fracture.cohesive_unloading = "mixed").
    Why the values are right: the thread count does not enter (2 threads reproduce the 1-thread run to the last
    digit); the tips leave the notch ends at about 0.22 ms, so 17-76 mm is a mean advance of 100-420 m/s,
    below 0.15 c_R, the range of dynamic ductile crack growth; no measured Chao crack speed exists to compare
    with (reference_data.md §1c: NOT FOUND). The mass scaling's added inertia shortens the cracks: the same deck
    without it (time.max_step_reduction = 1e9, the step halves instead) gave 66.3 / 50.5 mm with the branch law
    (session 17).
    The bounded law's band (sessions 40-42): 34.7-64.7 / 23.6-112.2 mm from 14 runs of 157d910.
    Earlier baselines, all with the branch law: 41.0-56.8 / 28.4-67.9 mm from 7 runs of the session-17 code
    on another machine (on the machine of sessions 30-40 two of those seven safeties fall outside it);
    34.7-37.9 / 25.2-39.4 mm from 7 runs of the session-10 code (the `own` mass-scaling bound); 26.8-36.3 /
    18.9-64.7 mm from 7 runs of the session-8 code; 28.4-48.9 / 25.2-69.5 mm from 7 runs of the code before
    dropped ties; 40 / 27 mm from 3 runs of the session-6 code; 50.5 / 53.7 mm from the code before mass scaling.
"""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))

CASE = "chao_2in"
END = "0.4 ms"
RAYLEIGH_M_S = 2876.0
RING_M = 3.16e-3

# The chaos band: (ensemble minimum, maximum) in metres, widened by BAND_RINGS lattice rings each way.
ENSEMBLE = {
    "upstream_axial_length_m": (22.039e-3, 56.829e-3),
    "downstream_axial_length_m": (17.295e-3, 75.805e-3),
}
BAND_RINGS = 2
TIE_LAW = "mixed"  # the law the band was drawn with
MIN_TURN_DEG = 45.0  # the experiment's turn; session-43 ensemble 50-167 deg, 14 of 14 >= 45 (session 40: 36-189)
CJ_SPEED_M_S = 2402.1  # reference_data.md §2, 180 kPa
NOTCH_LENGTH_M = 50.8e-3
BREATHING_PERIOD_S = 25e-6  # 2 pi R / c_0, R = 20.2 mm, c_0 = 5040 m/s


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
    # The band is the mixed tie law's: a run with another law (the shipped member with the bounded law lies
    # inside it) would pass for the wrong reason.
    law = chao_metrics.fracture.deck_value((Path(argv[0]) / "resolved.toml").read_text(), "fracture",
                                           "cohesive_unloading")
    ok = law == TIE_LAW
    print(f"{'ok  ' if ok else 'FAIL'} tie law {law!r}: the band's {TIE_LAW!r} (fracture.cohesive_unloading)")
    if not ok:
        fails.append("cohesive_unloading")
    # The front reaches the notch's upstream end (L/2)/U_CJ before its centre.
    lo = -0.5 * NOTCH_LENGTH_M / CJ_SPEED_M_S
    hi = lo + 0.5 * BREATHING_PERIOD_S
    fb = got.pop("first_break_after_front_s")
    ok = fb is not None and lo <= fb <= hi
    print(f"{'ok  ' if ok else 'FAIL'} first break {fb * 1e6:.1f} us after the front passed the notch centre, "
          f"in [{lo * 1e6:.1f}, {hi * 1e6:.1f}] us (front at the notch's upstream end .. half a breathing period on)")
    if not ok:
        fails.append("first_break_after_front_s")
    for key, (lo_m, hi_m) in ENSEMBLE.items():
        lo_b, hi_b = lo_m - BAND_RINGS * RING_M, hi_m + BAND_RINGS * RING_M
        v = got[key]
        ok = v is not None and lo_b <= v <= hi_b
        print(f"{'ok  ' if ok else 'FAIL'} {key}: {v * 1e3:.1f} mm in [{lo_b * 1e3:.1f}, {hi_b * 1e3:.1f}] mm "
              f"(ensemble {lo_m * 1e3:.1f}..{hi_m * 1e3:.1f} mm +- {BAND_RINGS} rings)")
        if not ok:
            fails.append(key)
    for side in ("upstream", "downstream"):
        s = m[f"tip_speed_{side}_m_s"]
        ok = 0 < s < RAYLEIGH_M_S
        print(f"{'ok  ' if ok else 'FAIL'} {side} mean tip speed {s:.0f} m/s in (0, c_R = {RAYLEIGH_M_S:.0f})")
        if not ok:
            fails.append(f"tip_speed_{side}")
    ext = m["downstream"]["circumferential_extent_deg"]
    ok = ext >= MIN_TURN_DEG
    print(f"{'ok  ' if ok else 'FAIL'} downstream crack turned round the tube: {ext:.0f} deg of arc >= "
          f"{MIN_TURN_DEG:.0f} deg (branched both ways: {'yes' if m['downstream']['branched'] else 'no'}, "
          f"theta {m['downstream']['theta_min_deg']:.0f}..{m['downstream']['theta_max_deg']:.0f} deg; not asserted)")
    if not ok:
        fails.append("turned_downstream")
    for side in ("upstream", "downstream"):
        # The severance time of summary.json is that of the first output frame found severed: none here.
        ok = not m[f"severed_{side}"] and m[f"severed_{side}_time_s"] is None
        print(f"{'ok  ' if ok else 'FAIL'} not severed {side} at {END} (severance time: "
              f"{m[f'severed_{side}_time_s']})")
        if not ok:
            fails.append(f"severed_{side}")
    print(json.dumps({k: m[k] for k in ("broken_links", "wall_s", "node_steps_per_s")}))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
