#!/usr/bin/python3
"""notch_stress.py — the stress near the notch in each snapshot of a detfrac run (docs/validation.md, the
criterion study and session 46): what a fracture threshold has to reach, whether the notch cracks at all, and
whether that converges with resolution.

    notch_stress.py OUT_DIR [OUT_DIR ...] [--window MM] [--initiation] [--plot PNG] [--markdown]

Per snapshot of OUT_DIR/particles.pvd (fields "stress", "plastic_strain", "displacement", and "damage" when
written): the largest maximum principal Cauchy stress σ1 and equivalent plastic strain among the particles
within --window mm (default 20) of the notch ends and 20° of the notch line, the same for the ligament column
(on the notch line, within the notch), and the largest σ1 of the intact wall 100–200 mm beyond the notch ends.
Positions are reference positions (points − displacement). The notch is read from OUT_DIR/resolved.toml.

--initiation: one row per run instead of the tables. The fracture threshold (fracture.threshold_factor ×
material.yield_stress of resolved.toml); the largest ligament σ1 of the snapshots before the first one with a
cracked particle (damage > 0: a crack disc placed, with a cohesive law before its ties open) and that peak
over the threshold; when that first cracked snapshot came; and from summary.json the cohesive ties placed and
opened and the first separated link. Where the peak sits on the flow surface (flow_state; the law of
resolved.toml): σ1 / σ_eq of the ligament particle with the peak, its ε_p and g(ε_p) = σ0 (1 + ε_p/ε0)^N, and
σ_eq / g with the plastic strain rate ε̇0 (σ_eq / g)^m it means: a yielding ligament's σ1 cannot pass
(σ1 / σ_eq) g (ε̇_p / ε̇0)^(1/m), so a threshold near that ceiling is reached or missed by a few percent of
constraint or rate. A peak between two snapshots is missed: with snapshots Δt apart, a
margin within the stress's change over Δt of 1 is not decided by the table (the first-crack columns are).
--plot PNG: the ligament's σ1 against time for every run, with each run's threshold and first crack.
"""
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import fracture  # noqa: E402
import script_args  # noqa: E402
from detfrac_vtu import read_pvd, read_vtu, stress_tensors  # noqa: E402

COLUMNS = ("t_s", "near_s1_Pa", "near_ep", "lig_s1_Pa", "lig_ep", "far_s1_Pa", "damage_max", "lig_peak_seq_Pa",
           "lig_peak_ep")


def snapshot_row(t_s, snap, zc_m, half_m, window_m):
    """One row of COLUMNS from a snapshot ({"points", "fields"}) of a tube notched at theta = 0."""
    F = snap["fields"]
    X = snap["points"] - F["displacement"]
    th = np.arctan2(X[:, 1], X[:, 0])
    dz = np.abs(X[:, 2] - zc_m)
    near = (np.abs(th) < np.radians(20)) & (dz < half_m + window_m)
    lig = near & (np.abs(th) < 1e-3) & (dz <= half_m)
    far = (dz > half_m + 0.1) & (dz < half_m + 0.2)
    S = stress_tensors(F["stress"])
    s1 = np.linalg.eigvalsh(S)[:, 2]
    ep = F["plastic_strain"][:, 0] if "plastic_strain" in F else np.zeros(len(s1))
    damage = float(np.max(F["damage"])) if "damage" in F else float("nan")

    def mx(a, m):
        return float(a[m].max()) if m.any() else float("nan")

    # the stress state and plastic strain of the ligament particle with the largest σ1 (flow_state)
    seq = ep_at = float("nan")
    if lig.any():
        i = np.flatnonzero(lig)[np.argmax(s1[lig])]
        dev = S[i] - np.trace(S[i]) / 3 * np.eye(3)
        seq, ep_at = float(np.sqrt(1.5 * np.sum(dev * dev))), float(ep[i])
    return (t_s, mx(s1, near), mx(ep, near), mx(s1, lig), mx(ep, lig), mx(s1, far), damage, seq, ep_at)


def initiation(rows, threshold_Pa):
    """The ligament's peak σ1 before the first cracked snapshot (all of them if none cracked): a dict with
    peak_Pa, peak_t_s, peak_ep, margin (peak / threshold) and first_crack_t_s (None: no snapshot cracked;
    nan: the snapshots carry no damage field)."""
    first = None
    if rows and np.isnan(rows[0][6]):
        first = float("nan")
    else:
        first = next((r[0] for r in rows if r[6] > 0), None)
    before = [r for r in rows if first is None or np.isnan(first) or r[0] < first]
    before = [r for r in before if not np.isnan(r[3])]
    if not before:
        return {"peak_Pa": float("nan"), "peak_t_s": float("nan"), "peak_ep": float("nan"),
                "margin": float("nan"), "first_crack_t_s": first, "peak_seq_Pa": float("nan"),
                "peak_particle_ep": float("nan")}
    best = max(before, key=lambda r: r[3])
    return {"peak_Pa": best[3], "peak_t_s": best[0], "peak_ep": best[4], "margin": best[3] / threshold_Pa,
            "first_crack_t_s": first, "peak_seq_Pa": best[7], "peak_particle_ep": best[8]}


def flow_state(peak, law):
    """Where the ligament's peak sits on the material's flow surface (methods.md §1.4, the thermo_viscoplastic
    law of resolved.toml): σ1 / σ_eq of the peak particle (1 in uniaxial hoop tension, 2/√3 = 1.155 in plane
    strain), the rate-independent flow stress g = σ0 (1 + ε_p/ε0)^N at its ε_p and the reference temperature
    (the ligament's adiabatic heating at ε_p ~ 0.01 is about 1 K, a softening under 0.1 %), σ_eq / g and the
    plastic strain rate the power law gives for it, ε̇0 (σ_eq / g)^m (none when σ_eq ≤ g). The Cauchy stress
    stands for the law's Kirchhoff stress (J within a percent of 1 in the ligament). None without the law."""
    if law is None or not np.isfinite(peak.get("peak_seq_Pa", float("nan"))) or not peak["peak_seq_Pa"] > 0:
        return None
    g = law["s0"] * (1 + max(peak["peak_particle_ep"], 0.0) / law["eps0"]) ** law["N"]
    over = peak["peak_seq_Pa"] / g
    return {"s1_over_seq": peak["peak_Pa"] / peak["peak_seq_Pa"], "g_Pa": g, "seq_over_g": over,
            "rate_1_s": law["rate0"] * over ** law["m"] if over > 1 else None}


def flow_law_of(out):
    """The thermo_viscoplastic law's σ0, ε0, N, m, ε̇0 from a run's resolved.toml, or None."""
    resolved = (out / "resolved.toml").read_text() if (out / "resolved.toml").is_file() else ""
    if fracture.deck_value(resolved, "material", "model") != "thermo_viscoplastic":
        return None
    keys = {"s0": "yield_stress", "eps0": "reference_plastic_strain", "N": "hardening_exponent",
            "m": "rate_sensitivity", "rate0": "reference_strain_rate"}
    law = {k: fracture.deck_value(resolved, "material", v) for k, v in keys.items()}
    return law if all(isinstance(v, float) for v in law.values()) else None


def threshold_of(out):
    """fracture.threshold_factor × material.yield_stress of a run's resolved.toml (Pa), or None."""
    resolved = (out / "resolved.toml").read_text() if (out / "resolved.toml").is_file() else ""
    k = fracture.deck_value(resolved, "fracture", "threshold_factor")
    s0 = fracture.deck_value(resolved, "material", "yield_stress")
    return float(k) * float(s0) if isinstance(k, float) and isinstance(s0, float) else None


def history(out, window_m):
    info = fracture.run_info(out)
    zc, half = info["zc"], 0.5 * info["ln"]
    return [snapshot_row(t, read_vtu(f), zc, half, window_m) for t, f in read_pvd(out / "particles.pvd")]


def us(t_s):
    if t_s is None:
        return "none"
    return "no damage field" if np.isnan(t_s) else f"{t_s * 1e6:.0f}"


def main(argv):
    ap = script_args.parser("notch_stress.py", __doc__, "OUT_DIR")
    ap.add_argument("--window", type=float, default=20.0, help="mm beyond the notch ends (default 20)")
    ap.add_argument("--initiation", action="store_true", help="one row per run: does the notch crack")
    ap.add_argument("--plot", metavar="PNG", help="the ligament's sigma_1 against time, every run")
    a = ap.parse_args(argv)
    if not a.window > 0:
        script_args.refuse(f"notch_stress.py: --window must be a positive number of mm, got {a.window}")
    outs = [Path(r) for r in a.runs]
    for out in outs:
        if not (out / "particles.pvd").is_file():
            script_args.refuse(f"notch_stress.py: {out / 'particles.pvd'} not found: OUT_DIR must be a detfrac "
                               "run's output directory")
    thresholds = {}
    for out in outs:
        thresholds[out] = threshold_of(out)
        if (a.initiation or a.plot) and thresholds[out] is None:
            script_args.refuse(f"notch_stress.py: {out / 'resolved.toml'}: no fracture.threshold_factor and "
                               "material.yield_stress to read the threshold from (--initiation and --plot need them)")
    histories = {out: history(out, a.window * 1e-3) for out in outs}

    if a.initiation:
        head = ("run", "threshold (MPa)", "ligament peak σ1 before the first crack (MPa)", "at (µs)",
                "ligament's largest ε_p then", "peak / threshold", "σ1 / σ_eq of the peak particle",
                "its ε_p; g(ε_p) (MPa)", "σ_eq / g; ε̇_p (1/s)", "first cracked snapshot (µs)",
                "ties placed / opened", "first separated link (µs)")
        if a.markdown:
            print("| " + " | ".join(head) + " |")
            print("|" + "---|" * len(head))
        else:
            print("  ".join(head))
        for out in outs:
            r = initiation(histories[out], thresholds[out])
            fr = fracture.run_info(out)["fracture"] or {}
            coh = fr.get("cohesive") or {}
            ties = f"{coh['ties']} / {coh['open_ties']}" if "ties" in coh else "—"
            sep = fr.get("first_break_time_s") if fr else None
            f = flow_state(r, flow_law_of(out))
            if f is None:
                state = ("—", "—", "—")
            else:
                rate = "none" if f["rate_1_s"] is None else f"{f['rate_1_s']:.2g}"
                state = (f"{f['s1_over_seq']:.3f}", f"{r['peak_particle_ep']:.4f}; {f['g_Pa'] / 1e6:.0f}",
                         f"{f['seq_over_g']:.3f}; {rate}")
            cells = (out.name, f"{thresholds[out] / 1e6:.0f}", f"{r['peak_Pa'] / 1e6:.0f}", us(r["peak_t_s"]),
                     f"{r['peak_ep']:.4f}", f"{r['margin']:.3f}") + state + (us(r["first_crack_t_s"]), ties,
                                                                             us(sep) if fr else "—")
            print(("| " + " | ".join(cells) + " |") if a.markdown else "  ".join(cells))
    else:
        for out in outs:
            if len(outs) > 1:
                print(f"# {out}")
            print("t (us)   near-notch max s1 (MPa)  max eps_p   ligament max s1 (MPa)  max eps_p   "
                  "far-wall max s1 (MPa)")
            for t, n1, ne, l1, le, f1, *_ in histories[out]:
                print(f"{t * 1e6:7.1f}  {n1 / 1e6:23.0f}  {ne:9.3f}  {l1 / 1e6:21.0f}  {le:9.3f}  {f1 / 1e6:21.0f}")

    if a.plot:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            script_args.refuse("notch_stress.py: --plot needs matplotlib (/usr/bin/python3 with python3-matplotlib)")
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for k, out in enumerate(outs):
            rows = histories[out]
            colour = f"C{k % 10}"
            ax.plot([r[0] * 1e6 for r in rows], [r[3] / 1e6 for r in rows], color=colour, lw=1.2, label=out.name)
            ax.axhline(thresholds[out] / 1e6, color=colour, ls=":", lw=0.8)
            first = initiation(rows, thresholds[out])["first_crack_t_s"]
            if first is not None and not np.isnan(first):
                ax.axvline(first * 1e6, color=colour, ls="--", lw=0.8)
        ax.set_xlabel("t (µs; the front reaches the specimen at 0)")
        ax.set_ylabel("largest σ1 of the notch ligament (MPa)")
        ax.set_title("Notch ligament against the fracture threshold (dotted); first cracked snapshot (dashed)",
                     fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
        print(f"wrote {a.plot}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
