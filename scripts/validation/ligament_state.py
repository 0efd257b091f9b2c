#!/usr/bin/python3
"""ligament_state.py — what holds a notched tube together: the stress, strain and temperature of the particles
that still join the cracked wall to each end (ligament.csv), against the fracture threshold
(docs/validation.md, "what holds the 3 in"; the criterion: methods.md §2.7, docs/theory.md §6b).

    ligament_state.py OUT_DIR [--at T_MS] [--history] [--markdown]

Reads OUT_DIR/ligament.csv (one smallest set of particles whose removal would sever each side; written at the
end of a run), OUT_DIR/resolved.toml (fracture.threshold_factor x material.yield_stress, fracture.stress) and
the snapshot of OUT_DIR/particles.pvd at or before --at (default: the last). For each side's ligament particles:

- the criterion stress σ1 over the threshold: with fracture.stress = "through_thickness" the largest principal
  value of the column average of the Cauchy stress (the members of the particle's column through the wall,
  weighted by their reference radius, as the volumes of the layers are; a member cut off by a broken link is
  counted, as the snapshot does not say which are), else the particle's own;
- the column's membrane stresses along the tube (σ_zz, the one a ring crack needs) and round it (σ_θθ);
- equivalent plastic strain, temperature.
With --history the largest σ1/threshold any of these particles reached in every snapshot, and when: whether
the ligament was ever near breaking and has unloaded since.

A particle whose σ1 stays under the threshold holds; if every ligament particle sits well under it and its
σ_zz is small or compressive, what is missing is load, not strength.
"""
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
from detfrac_vtu import read_pvd, read_vtu, stress_tensors  # noqa: E402

SIDES = {-1: "upstream", 1: "downstream"}


def deck_number(resolved, section, key, default):
    """One value of resolved.toml in SI (report.py's reader, which reads a quantity's SI annotation)."""
    from report import deck_value

    v = deck_value(resolved, section, key)
    return float(v) if isinstance(v, float) else default


def deck_string(resolved, section, key, default):
    cur = None
    for line in resolved.splitlines():
        s = line.split("#", 1)[0].strip()
        if s.startswith("[") and s.endswith("]"):
            cur = s.strip("[]").strip()
        elif cur == section and "=" in s and s.split("=", 1)[0].strip() == key:
            return s.split("=", 1)[1].strip().strip('"')
    return default


def match(X, z_m, theta_deg, r_m, tol_m):
    """Index of the snapshot particle at each reference position (nearest; -1 beyond tol_m)."""
    th = np.radians(theta_deg)
    P = np.column_stack([r_m * np.cos(th), r_m * np.sin(th), z_m])
    out = np.full(len(P), -1, dtype=np.int64)
    for k, p in enumerate(P):
        near = np.flatnonzero(np.abs(X[:, 2] - p[2]) < tol_m)
        if near.size:
            d = np.linalg.norm(X[near] - p, axis=1)
            j = int(np.argmin(d))
            if d[j] < tol_m:
                out[k] = near[j]
    return out


def column_members(X, th, rm, i, spacing_m):
    """The particles of i's column through the wall: the reference sites within half a spacing of i's along
    the tube and round it (the layers share a column's z and θ; a jittered site moves by under half).
    th: every site's angle, rm: the mean wall radius (computed once per snapshot)."""
    dth = (th - th[i] + math.pi) % (2 * math.pi) - math.pi
    return np.flatnonzero((np.abs(X[:, 2] - X[i, 2]) < 0.5 * spacing_m) & (np.abs(dth) * rm < 0.5 * spacing_m))


def state(snap, lig, threshold_pa, through_thickness, spacing_m):
    """Per side: the figures of the module doc for the ligament particles lig = {side: indices}."""
    F = snap["fields"]
    X = snap["points"] - F["displacement"]
    S = stress_tensors(F["stress"])
    r = np.hypot(X[:, 0], X[:, 1])
    th_all, rm = np.arctan2(X[:, 1], X[:, 0]), np.median(r)
    ep = F["plastic_strain"][:, 0] if "plastic_strain" in F else np.full(len(X), np.nan)
    T = F["temperature"][:, 0] if "temperature" in F else np.full(len(X), np.nan)
    res = {}
    for side, idx in lig.items():
        s1, szz, stt = [], [], []
        for i in idx:
            if through_thickness:
                mem = column_members(X, th_all, rm, i, spacing_m)
                w = r[mem]
                Sc = (S[mem] * w[:, None, None]).sum(axis=0) / w.sum()
            else:
                Sc = S[i]
            s1.append(np.linalg.eigvalsh(Sc)[2])
            # Hoop and axial directions at the site (reference angle; the flaps turn, the ligament little).
            th = math.atan2(X[i, 1], X[i, 0])
            e_t = np.array([-math.sin(th), math.cos(th), 0.0])
            szz.append(Sc[2, 2])
            stt.append(e_t @ Sc @ e_t)
        s1, szz, stt = np.array(s1), np.array(szz), np.array(stt)
        res[side] = {
            "n": len(idx),
            "ratio_max": float(s1.max() / threshold_pa) if len(idx) else float("nan"),
            "ratio_median": float(np.median(s1) / threshold_pa) if len(idx) else float("nan"),
            "szz_median_Pa": float(np.median(szz)) if len(idx) else float("nan"),
            "stt_median_Pa": float(np.median(stt)) if len(idx) else float("nan"),
            "ep_max": float(np.nanmax(ep[idx])) if len(idx) else float("nan"),
            "ep_median": float(np.nanmedian(ep[idx])) if len(idx) else float("nan"),
            "T_max_K": float(np.nanmax(T[idx])) if len(idx) else float("nan"),
        }
    return res


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    out = Path(argv[0])
    opts = argv[1:]
    at_ms = None
    if "--at" in opts:
        try:
            at_ms = float(opts[opts.index("--at") + 1])
        except (IndexError, ValueError):
            print("ligament_state.py: --at needs a time in ms, e.g. --at 1.2", file=sys.stderr)
            return 2
    known = {"--at", "--history", "--markdown"}
    for o in opts:
        if o.startswith("--") and o not in known:
            print(f"ligament_state.py: unknown option {o} (allowed: {', '.join(sorted(known))})", file=sys.stderr)
            return 2
    for f in ("ligament.csv", "particles.pvd", "resolved.toml"):
        if not (out / f).is_file():
            print(f"ligament_state.py: {out / f} not found: OUT_DIR must be a finished (or stopped) detfrac run "
                  "with fracture and a notch", file=sys.stderr)
            return 2
    resolved = (out / "resolved.toml").read_text()
    sigma0 = deck_number(resolved, "material", "yield_stress", 275e6)
    factor = deck_number(resolved, "fracture", "threshold_factor", 3.0)
    spacing = deck_number(resolved, "particles", "spacing", 1.58e-3)
    through = deck_string(resolved, "fracture", "stress", "particle") == "through_thickness"
    threshold = factor * sigma0
    rows = np.atleast_1d(np.genfromtxt(out / "ligament.csv", delimiter=",", names=True))
    series = read_pvd(out / "particles.pvd")
    if not series:
        print(f"ligament_state.py: {out / 'particles.pvd'} lists no snapshot", file=sys.stderr)
        return 1
    pick = series[-1]
    if at_ms is not None:
        before = [s for s in series if s[0] <= at_ms * 1e-3 + 1e-9]
        if not before:
            print(f"ligament_state.py: no snapshot at or before {at_ms} ms (first {series[0][0] * 1e3:.4g} ms)",
                  file=sys.stderr)
            return 2
        pick = before[-1]
    snap = read_vtu(pick[1])
    X = snap["points"] - snap["fields"]["displacement"]
    lig = {}
    for side in SIDES:
        sel = rows[rows["side"] == side] if rows.size else rows
        idx = match(X, sel["z_m"], sel["theta_deg"], sel["r_m"], 0.3 * spacing) if sel.size else np.array([], int)
        lig[side] = idx[idx >= 0]
    res = state(snap, lig, threshold, through, spacing)
    what = "column-average" if through else "particle"
    print(f"{out}: snapshot t = {pick[0] * 1e3:.4g} ms; threshold {factor:g} x {sigma0 / 1e6:.0f} MPa = "
          f"{threshold / 1e6:.0f} MPa on the {what} sigma_1")
    if "--markdown" in opts:
        print("| side | particles | σ1/threshold max / median | σ_zz, σ_θθ median (MPa) | ε_p max / median | "
              "T max (K) |")
        print("|---|---|---|---|---|---|")
        for side, name in SIDES.items():
            r = res[side]
            print(f"| {name} | {r['n']} | {r['ratio_max']:.2f} / {r['ratio_median']:.2f} | "
                  f"{r['szz_median_Pa'] / 1e6:.0f}, {r['stt_median_Pa'] / 1e6:.0f} | {r['ep_max']:.3f} / "
                  f"{r['ep_median']:.3f} | {r['T_max_K']:.0f} |")
    else:
        for side, name in SIDES.items():
            r = res[side]
            print(f"  {name:10s} {r['n']:4d} particles: sigma_1/threshold max {r['ratio_max']:.3f}, median "
                  f"{r['ratio_median']:.3f}; sigma_zz median {r['szz_median_Pa'] / 1e6:.0f} MPa, sigma_tt median "
                  f"{r['stt_median_Pa'] / 1e6:.0f} MPa; eps_p max {r['ep_max']:.3f}, median {r['ep_median']:.3f}; "
                  f"T max {r['T_max_K']:.0f} K")
    if "--history" in opts:
        print("  history: t (ms), largest sigma_1/threshold of the upstream / downstream ligament particles")
        peak = {s: (-1.0, None) for s in SIDES}
        for t, f in series:
            if t > pick[0] + 1e-12:
                break
            h = state(read_vtu(f), lig, threshold, through, spacing)
            print(f"  {t * 1e3:8.4f}  {h[-1]['ratio_max']:.3f} / {h[1]['ratio_max']:.3f}")
            for s in SIDES:
                if h[s]["ratio_max"] > peak[s][0]:
                    peak[s] = (h[s]["ratio_max"], t)
        for s, name in SIDES.items():
            if peak[s][1] is not None:
                print(f"  {name}: peak {peak[s][0]:.3f} of the threshold at {peak[s][1] * 1e3:.4g} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
