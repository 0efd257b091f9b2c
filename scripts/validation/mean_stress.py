#!/usr/bin/python3
"""mean_stress.py — how many particles of a Chao run carry a mean stress that a thin wall cannot carry: the mark
of a spurious dilatation of the EFG kinematics beside the cracks (issue 7; docs/validation.md, session 34,
"Where the 2.1e5 N came from").

    /usr/bin/python3 scripts/validation/mean_stress.py OUT_DIR [OUT_DIR ...] [--times T1,T2,... (ms)]
                     [--limits L1,L2,... (GPa)] [--markdown]

Why: in a wall of 0.89 mm under a few MPa of gas the radial stress is nearly zero (plane stress), so the mean
stress σ_m = (σ_θθ + σ_zz + σ_rr)/3 is at most 2σ_f/3 in equibiaxial tension or compression, σ_f the flow
stress: about 0.33 GPa for the 0.5 GPa that Al 6061-T6 reaches here hardened and at a high rate. Plastic flow
keeps the volume, so a particle beyond that carries the hydrostatic stress K (det F − 1) of a volume change the
material did not make (K = 68 GPa: 1 GPa is 1.5 % of volume).

For each snapshot of OUT_DIR/particles.pvd nearest each time (default 0.3, 0.44, 0.6, 1, 2, 3 ms) it prints the
particles not eroded and not free (damage < 1), how many have σ_m above each limit (default 0.5 and 1 GPa) and below minus it, and the
largest and smallest σ_m, from the `stress` field (Cauchy xx yy zz xy yz xz; σ_m is a third of its trace).
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import detfrac_vtu  # noqa: E402
import script_args  # noqa: E402


def counts(stress, eroded, limits_Pa, damage=None):
    """(live particles, [(n above +L, n below −L) per limit L], largest σ_m, smallest σ_m) of one snapshot's
    stress (n x 6, Pa), eroded and damage (n x 1 or None) fields. A particle with damage 1 has lost every link:
    a free fragment, whose stress is what it carried when it came free and acts on nothing, so it is not
    live either."""
    sm = np.asarray(stress)[:, :3].mean(axis=1)
    live = np.ones(len(sm), bool) if eroded is None else np.asarray(eroded)[:, 0] < 0.5
    if damage is not None:
        live &= np.asarray(damage)[:, 0] < 1.0
    sm = sm[live]
    return int(live.sum()), [(int((sm > L).sum()), int((sm < -L).sum())) for L in limits_Pa], sm.max(), sm.min()


def main(argv):
    ap = script_args.parser("mean_stress.py", __doc__, "OUT_DIR")
    ap.add_argument("--times", type=script_args.floats, default=[0.3, 0.44, 0.6, 1, 2, 3], help="ms, comma-separated")
    ap.add_argument("--limits", type=script_args.floats, default=[0.5, 1.0], help="GPa, comma-separated")
    a = ap.parse_args(argv)
    times_ms, limits_GPa, md, runs = a.times, a.limits, a.markdown, [Path(r) for r in a.runs]
    head = ["run", "t (ms)", "live"] + [f"σ_m > {L:g} / < −{L:g} GPa" for L in limits_GPa] + ["max / min σ_m (GPa)"]
    print("| " + " | ".join(head) + " |" if md else "  ".join(head))
    if md:
        print("|" + "---|" * len(head))
    for out in runs:
        pvd = out / "particles.pvd"
        if not pvd.exists():
            script_args.refuse(f"mean_stress.py: {pvd} not found (a run's output folder is needed)")
        series = detfrac_vtu.read_pvd(pvd)
        seen = set()
        for t_ms in times_ms:
            t, path = min(series, key=lambda s: abs(s[0] - 1e-3 * t_ms))
            if path in seen:
                continue
            seen.add(path)
            snap = detfrac_vtu.read_vtu(path)
            f = snap["fields"]
            if "stress" not in f:
                script_args.refuse(f"mean_stress.py: {path} has no stress field (output.fields)")
            live, c, smax, smin = counts(f["stress"], f.get("eroded"), [1e9 * L for L in limits_GPa],
                                              f.get("damage"))
            cells = [out.name, f"{1e3 * t:.2f}", str(live)] + [f"{a} / {b}" for a, b in c] + \
                [f"{smax / 1e9:.2f} / {smin / 1e9:.2f}"]
            print("| " + " | ".join(cells) + " |" if md else "  ".join(cells))


if __name__ == "__main__":
    main(sys.argv[1:])
