#!/usr/bin/python3
"""The counts of scripts/validation/mean_stress.py on a stress field whose answers are known: five particles
with mean stresses 0.1, 0.6, 1.2, −0.7 and −1.5 GPa (built from diagonal and shear parts, the shear not
counting), one of the 1.2 GPa ones eroded; the counts above and below ±0.5 and ±1 GPa, the live count and the
extremes must come back exactly, and without the eroded field every particle counts. With the damage field,
a free fragment (damage 1: the −1.5 GPa one) no longer counts.
Usage: test_mean_stress.py"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))
import mean_stress  # noqa: E402


def main():
    fails = []
    means = [0.1e9, 0.6e9, 1.2e9, -0.7e9, -1.5e9, 1.2e9]
    stress = []
    for k, m in enumerate(means):
        d = np.array([m + 0.3e9, m - 0.1e9, m - 0.2e9])  # trace 3m
        stress.append(list(d) + [0.4e9 * k, -0.2e9, 0.1e9])
    eroded = np.array([[0], [0], [0], [0], [0], [1]])
    live, c, smax, smin = mean_stress.counts(np.array(stress), eroded, [0.5e9, 1e9])
    for what, got, want in [("live", live, 5), ("> 0.5 / < −0.5", c[0], (2, 2)), ("> 1 / < −1", c[1], (1, 1))]:
        if got != want:
            fails.append(f"{what}: got {got}, want {want}")
    if abs(smax - 1.2e9) > 1e-3 or abs(smin + 1.5e9) > 1e-3:
        fails.append(f"extremes {smax}, {smin}")
    live, c, _, _ = mean_stress.counts(np.array(stress), None, [1e9])
    if live != 6 or c[0] != (2, 1):
        fails.append(f"without eroded: {live}, {c}")
    damage = np.array([[0.2], [0.0], [0.9], [0.5], [1.0], [0.0]])
    live, c, _, smin = mean_stress.counts(np.array(stress), eroded, [1e9], damage)
    if live != 4 or c[0] != (1, 0) or abs(smin + 0.7e9) > 1e-3:
        fails.append(f"with damage: {live}, {c}, {smin}")
    if fails:
        print("FAIL:\n  " + "\n  ".join(fails))
        sys.exit(1)
    print("mean_stress: counts as built")


if __name__ == "__main__":
    main()
