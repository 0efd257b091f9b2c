#!/usr/bin/python3
"""notch_stress.py — the stress near the notch in each snapshot of a detfrac run (docs/validation.md, the
criterion study): what a fracture threshold has to reach, and whether that converges with resolution.

    notch_stress.py OUT_DIR [--window MM]

Per snapshot of OUT_DIR/particles.pvd (fields "stress", "plastic_strain", "displacement"): the largest maximum
principal Cauchy stress σ1 and equivalent plastic strain among the particles within --window mm (default 20)
of the notch ends and 20° of the notch line, the same for the ligament column (on the notch line), and the
largest σ1 of the intact wall 100–200 mm beyond the notch ends. Positions are reference positions (points −
displacement). The notch is read from OUT_DIR/resolved.toml.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import fracture  # noqa: E402
from detfrac_vtu import read_pvd, read_vtu, stress_tensors  # noqa: E402


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    out = Path(argv[0])
    if not (out / "particles.pvd").is_file():
        print(f"notch_stress.py: {out / 'particles.pvd'} not found: OUT_DIR must be a detfrac run's output "
              "directory", file=sys.stderr)
        return 2
    window_m = float(argv[argv.index("--window") + 1]) * 1e-3 if "--window" in argv else 0.02
    info = fracture.run_info(out)
    zc, half = info["zc"], 0.5 * info["ln"]
    print("t (us)   near-notch max s1 (MPa)  max eps_p   ligament max s1 (MPa)  max eps_p   far-wall max s1 (MPa)")
    for t, f in read_pvd(out / "particles.pvd"):
        d = read_vtu(f)
        F = d["fields"]
        X = d["points"] - F["displacement"]
        th = np.arctan2(X[:, 1], X[:, 0])
        dz = np.abs(X[:, 2] - zc)
        near = (np.abs(th) < np.radians(20)) & (dz < half + window_m)
        lig = near & (np.abs(th) < 1e-3) & (dz <= half)
        far = (dz > half + 0.1) & (dz < half + 0.2)
        S = stress_tensors(F["stress"])
        s1 = np.linalg.eigvalsh(S)[:, 2]
        ep = F["plastic_strain"][:, 0] if "plastic_strain" in F else np.zeros(len(s1))

        def mx(a, m):
            return a[m].max() if m.any() else float("nan")

        print(f"{t * 1e6:7.1f}  {mx(s1, near) / 1e6:23.0f}  {mx(ep, near):9.3f}  {mx(s1, lig) / 1e6:21.0f}  "
              f"{mx(ep, lig):9.3f}  {mx(s1, far) / 1e6:21.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
