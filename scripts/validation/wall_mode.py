#!/usr/bin/python3
"""wall_mode.py — is the spurious mean stress of a Chao run the through-wall mode of three-layer columns?
(docs/theory.md §3, "The through-wall mean-stress mode"; docs/validation.md, session 36.)

    /usr/bin/python3 scripts/validation/wall_mode.py OUT_DIR [OUT_DIR ...] [--limit GPa (0.5)] [--markdown]

Reads OUT_DIR/checkpoint.h5 (the code's own F, Kirchhoff τ, temperature, eroded and screened flags) and the
snapshot of OUT_DIR/particles.pvd at the checkpoint's time (its points less its displacement give the reference
positions, hence the layers and the columns, and the damage: a particle with every link broken is a free
fragment whose stale stress acts on nothing, and is not counted live). For the live particles with |σ_m| above the limit it prints:
  * how many there are, and the share whose τ_m equals K ln J − 3Kα ΔT of the code's F to 1e-3 of the strain
    (the hypoelastic law's exact trace: then the stress is the code's kinematics', not an integration error);
  * over the complete columns (three members, all live) whose middle member is one of them: the median
    wall-normal Cauchy stress σ_nn by layer (n = F⁻ᵀN / |F⁻ᵀN|, N the reference radial direction), the median
    ratio of the middle's σ_nn to the faces' mean (the mode (1, −2, 1) gives −2), and the median column mean
    of σ_nn and of ln J, weighted by the layers' volumes (∝ r; the mode's weighted mean is zero);
  * over the complete live columns with a cracked member (damage > 0): the mode's amplitude in ln J, the
    middle member's ln J less the r-weighted linear fit through the column (its 90th percentile and largest
    magnitude, and how many columns pass 0.01 and 0.03). The hypoelastic mean stress K ln J resists that
    motion; the filter and the mean-stress limit take that resistance away, and this shows what the motion
    does then (docs/validation.md, session 37).
K = E/(3(1 − 2ν)), α and the reference temperature come from the run's resolved deck in the checkpoint. The
check of τ_m uses K at the reference temperature: with material.temperature_dependence = "seed" the share is lower
for hot particles, and with the filter or the mean-stress limit on it is not expected to hold (both change τ_m
and not F).
"""
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import detfrac_vtu  # noqa: E402
import script_args  # noqa: E402


def deck_number(toml, key):
    """The leading number of key = "..." (or key = number) in the resolved deck's text."""
    m = re.search(r"^\s*" + re.escape(key) + r"\s*=\s*\"?\s*([-+0-9.eE]+)", toml, re.M)
    if not m:
        script_args.refuse(f"wall_mode.py: the checkpoint's resolved deck has no {key}")
    return float(m.group(1))


def clusters(values, tol):
    """Labels 0, 1, ... of the values grouped where sorted neighbours lie within tol (robust to the snapshot's
    float32 rounding, which bins of a fixed width are not: a value may fall either side of a bin edge)."""
    order = np.argsort(values)
    labels = np.empty(len(values), np.int64)
    labels[order] = np.concatenate([[0], np.cumsum(np.diff(values[order]) > tol)])
    return labels


def column_keys(X):
    """A label per particle for its lattice column (θ, z): θ and z grouped by clusters(), the two ends of the
    θ range joined across ±π."""
    theta = np.arctan2(X[:, 1], X[:, 0])
    lt = clusters(theta, 1e-4)
    if theta.min() + 2 * np.pi - theta.max() < 1e-4:
        lt[lt == lt.max()] = 0
    lz = clusters(X[:, 2], 1e-5)
    return lt * (lz.max() + 1) + lz


def complete_columns(X, layer, live):
    """The member lists (inner, middle, outer) of the columns with three members, one per layer, all live."""
    key = {}
    for i, k in enumerate(column_keys(X)):
        key.setdefault(k, []).append(i)
    for members in key.values():
        if len(members) != 3:
            continue
        members = sorted(members, key=lambda j: layer[j])
        if [layer[j] for j in members] == [0, 1, 2] and all(live[j] for j in members):
            yield members


def column_patterns(X, layer, live, bad, F, sigma, lnJ):
    """Per complete column (3 live members) whose middle member is bad: (σ_nn inner, middle, outer), the
    members' ln J in the same order, and the members' weights r (a cell-centred layer's volume is ∝ r).
    X reference positions (n x 3), layer (n,) 0 inner .. 2 outer, F (n x 3 x 3), sigma Cauchy (n x 3 x 3)."""
    r = np.hypot(X[:, 0], X[:, 1])
    snn, lj, w = [], [], []
    for members in complete_columns(X, layer, live):
        if not bad[members[1]]:
            continue
        row = []
        for j in members:
            N = np.array([X[j, 0], X[j, 1], 0.0]) / r[j]
            n = np.linalg.solve(F[j].T, N)  # F⁻ᵀN: the deformed normal of the reference surface r = const
            n /= np.linalg.norm(n)
            row.append(n @ sigma[j] @ n)
        snn.append(row)
        lj.append([lnJ[j] for j in members])
        w.append([r[j] for j in members])
    return np.array(snn).reshape(-1, 3), np.array(lj).reshape(-1, 3), np.array(w).reshape(-1, 3)


def mode_residual(g, r, w):
    """Row-wise: the middle member's part of g (n x 3, inner .. outer) that the w-weighted linear fit in r
    leaves, g_1 − (a + b r_1): the through-wall mode's amplitude in g, what the filter takes off τ_m. Adding
    a + b r to a row leaves it unchanged; for equal weights and spacing it is (2/3)(g_1 − (g_0 + g_2)/2)."""
    W = w.sum(axis=1)
    rb, gb = (w * r).sum(axis=1) / W, (w * g).sum(axis=1) / W
    b = (w * (r - rb[:, None]) * (g - gb[:, None])).sum(axis=1) / (w * (r - rb[:, None]) ** 2).sum(axis=1)
    return g[:, 1] - (gb + b * (r[:, 1] - rb))


def kinematic_mode(X, layer, live, lnJ, cracked):
    """Per complete live column: the ln J mode amplitude (mode_residual with weights r) and whether any member
    is cracked. Where the mean stress follows ln J (the hypoelastic law), that stress holds this motion back;
    with the filter or the mean-stress limit nothing volumetric does."""
    r = np.hypot(X[:, 0], X[:, 1])
    rows, rr, cr = [], [], []
    for members in complete_columns(X, layer, live):
        rows.append([lnJ[j] for j in members])
        rr.append([r[j] for j in members])
        cr.append(any(cracked[j] for j in members))
    rows, rr = np.array(rows).reshape(-1, 3), np.array(rr).reshape(-1, 3)
    return mode_residual(rows, rr, rr), np.array(cr, dtype=bool)


def weighted_mean(a, w):
    """Row-wise Σ w a / Σ w."""
    return (a * w).sum(axis=1) / w.sum(axis=1)


def main(argv):
    ap = script_args.parser("wall_mode.py", __doc__, "OUT_DIR")
    ap.add_argument("--limit", type=float, default=0.5, help="GPa")
    a = ap.parse_args(argv)
    limit_GPa, md, runs = a.limit, a.markdown, [Path(r) for r in a.runs]
    import h5py
    head = ["run", "t (ms)", f"live, |σ_m| > {limit_GPa:g} GPa", "τ_m = K ln J − 3Kα ΔT", "columns",
            "σ_nn in / mid / out (GPa)", "mid / faces", "column σ_nn (GPa)", "column ln J",
            "ln J mode, cracked columns: p90 / max, > 0.01, > 0.03"]
    print("| " + " | ".join(head) + " |" if md else "  ".join(head))
    if md:
        print("|" + "---|" * len(head))
    for out in runs:
        ck_path, pvd = out / "checkpoint.h5", out / "particles.pvd"
        for p in (ck_path, pvd):
            if not p.exists():
                script_args.refuse(f"wall_mode.py: {p} not found (a run's output folder with a checkpoint is needed)")
        ck = h5py.File(ck_path, "r")
        t_ck = float(ck["solid.times"][0, 0])
        t, path = min(detfrac_vtu.read_pvd(pvd), key=lambda s: abs(s[0] - t_ck))
        if abs(t - t_ck) > 1e-7:
            script_args.refuse(f"wall_mode.py: no snapshot at the checkpoint's time {t_ck:.6g} s in {pvd} (nearest {t:.6g} s)")
        snap = detfrac_vtu.read_vtu(path)
        if "displacement" not in snap["fields"]:
            script_args.refuse(f"wall_mode.py: {path} has no displacement field (output.fields)")
        X = snap["points"] - snap["fields"]["displacement"]
        toml = bytes(ck["run.resolved_toml"][:, 0]).decode()
        E, nu = deck_number(toml, "youngs_modulus") * 1e9, deck_number(toml, "poisson_ratio")
        alpha, T0 = deck_number(toml, "thermal_expansion"), deck_number(toml, "reference_temperature")
        K = E / (3 * (1 - 2 * nu))
        F = ck["solid.F"][:].reshape(-1, 3, 3)
        tau = ck["solid.vp_tau"][:].reshape(-1, 3, 3)
        T = ck["solid.vp_eqps_rate_T"][:][:, 2]
        live = ck["solid.eroded"][:, 0] == 0
        live &= ck["solid.screen"][:, 0] != 2
        if "damage" in snap["fields"]:  # a free fragment (every link broken) keeps a stale stress on nothing
            live &= snap["fields"]["damage"][:, 0] < 1.0
        J = np.linalg.det(F)
        lnJ = np.log(np.where(J > 0, J, np.nan))
        sigma = tau / J[:, None, None]
        sm = np.trace(sigma, axis1=1, axis2=2) / 3
        bad = live & (np.abs(sm) > 1e9 * limit_GPa)
        taum = np.trace(tau, axis1=1, axis2=2) / 3
        exact = np.abs(taum / K - (lnJ - 3 * alpha * (T - T0))) < 1e-3
        r = np.hypot(X[:, 0], X[:, 1])
        layer = np.round((r - r.min()) / (r.max() - r.min()) * 2).astype(int)
        snn, lj, w = column_patterns(X, layer, live, bad, F, sigma, lnJ)
        cracked = snap["fields"]["damage"][:, 0] > 0 if "damage" in snap["fields"] else np.zeros(len(X), bool)
        mode, in_crack = kinematic_mode(X, layer, live, lnJ, cracked)
        mc = np.abs(mode[in_crack])
        kin = (f"{np.quantile(mc, 0.9):.4f} / {mc.max():.3f}, {int((mc > 0.01).sum())}, {int((mc > 0.03).sum())}"
               f" of {len(mc)}" if len(mc) else "-")
        if len(snn):
            med = np.median(snn, axis=0) / 1e9
            ratio = np.median(snn[:, 1] / (0.5 * (snn[:, 0] + snn[:, 2])))
            cells = [out.name, f"{1e3 * t_ck:.3f}", f"{int(live.sum())}, {int(bad.sum())}",
                     f"{100 * exact[bad].mean():.0f} %", str(len(snn)),
                     f"{med[0]:+.2f} / {med[1]:+.2f} / {med[2]:+.2f}", f"{ratio:.2f}",
                     f"{np.median(weighted_mean(snn, w)) / 1e9:+.3f}", f"{np.median(weighted_mean(lj, w)):+.4f}", kin]
        else:
            cells = [out.name, f"{1e3 * t_ck:.3f}", f"{int(live.sum())}, {int(bad.sum())}",
                     f"{100 * exact[bad].mean():.0f} %" if bad.any() else "-", "0", "-", "-", "-", "-", kin]
        print("| " + " | ".join(cells) + " |" if md else "  ".join(cells))


if __name__ == "__main__":
    main(sys.argv[1:])
