#!/usr/bin/python3
"""crack_ensemble.py — the regression deck's crack lengths as ensembles, one per tie law (or any other change),
and how far each lies from a reference ensemble beyond the chaos (docs/validation.md, sessions 38-43).

    /usr/bin/python3 scripts/validation/crack_ensemble.py [--table CSV | --no-table]
                                                          [--add NAME=OUT_DIR[,OUT_DIR...]]... [--until T_S]
                                                          [--against NAME] [--markdown]

The members come from the table (default docs/validation/runs/regression_ensembles.csv: law, safety, up_mm,
down_mm, session; lines starting with # are comments) and from run folders given with --add (their axial crack
past each notch end from chao_metrics.py, the same numbers as check_chao.py reads; NAME replaces a table
ensemble of that name; --until T_S reads them at that time, as chao_metrics.py --until does; --no-table leaves
the table out, for ensembles of run folders alone). For each ensemble and side: n, mean ± sample sd, median and range. Against the
reference (--against, default "mixed", the deck default from session 43): the difference of the means in mm
and in standard errors of that difference (Welch: √(s_a²/n_a + s_b²/n_b)), and the Mann-Whitney U (pairs
a > b, ties ½) with its normal z, corrected for ties: z = (U − n_a n_b/2) / √(n_a n_b/12 · (n + 1 − Σ(t³ − t)/(n (n − 1)))).
A chaotic deck's members are exchangeable draws, so these say whether a change moves the cracks by more than the
chaos does; |z| or |Δ/SE| near 2 or beyond is a change, near 1 or below is not shown. The two-sided p of U
(exact over every split of the pooled members while there are at most 200,000, mann_whitney_p) is printed too,
since for small ensembles the normal z overstates the evidence.
"""
import csv
import itertools
import math
import statistics as st
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import script_args  # noqa: E402

TABLE = Path(__file__).resolve().parents[2] / "docs" / "validation" / "runs" / "regression_ensembles.csv"
SIDES = ("up", "down")


def read_table(path):
    """{name: {"up": [mm], "down": [mm]}} from the CSV, in its order."""
    ens = {}
    with open(path, newline="") as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        for r in rows:
            e = ens.setdefault(r["law"], {"up": [], "down": []})
            e["up"].append(float(r["up_mm"]))
            e["down"].append(float(r["down_mm"]))
    return ens


def from_runs(dirs, until_s=None):
    """The axial crack past each notch end (mm) of each run folder, as chao_metrics.py measures it (at until_s,
    or at the run's end)."""
    import chao_metrics

    e = {"up": [], "down": []}
    for d in dirs:
        r = chao_metrics.metrics(d, until_s)
        e["up"].append(r["upstream"]["axial_length_m"] * 1e3)
        e["down"].append(r["downstream"]["axial_length_m"] * 1e3)
    return e


def describe(v):
    return {"n": len(v), "mean": st.mean(v), "sd": st.stdev(v) if len(v) > 1 else 0.0, "median": st.median(v),
            "min": min(v), "max": max(v)}


def welch(a, b):
    """Difference of the means and its standard error."""
    da, db = describe(a), describe(b)
    se = math.sqrt(da["sd"] ** 2 / da["n"] + db["sd"] ** 2 / db["n"])
    return da["mean"] - db["mean"], se


def mann_whitney(a, b):
    """U (pairs with a above b, ties counted ½) and its tie-corrected normal z."""
    u = u_score(a, b)
    na, nb = len(a), len(b)
    n = na + nb
    counts = {}
    for v in a + b:
        counts[v] = counts.get(v, 0) + 1
    ties = sum(t ** 3 - t for t in counts.values())
    var = na * nb / 12.0 * (n + 1 - ties / (n * (n - 1)))
    z = (u - na * nb / 2.0) / math.sqrt(var) if var > 0 else 0.0
    return u, z


def u_score(a, b):
    """U alone: pairs with a above b, ties ½."""
    return sum(1.0 if x > y else 0.5 if x == y else 0.0 for x in a for y in b)


def split_us(a, b, max_splits):
    """U of every split of the pooled a + b values into groups of len(a) and len(b) (the first group's), or None
    if there are more than max_splits splits."""
    na, pooled = len(a), list(a) + list(b)
    if math.comb(len(pooled), na) > max_splits:
        return None
    us = []
    for picked in itertools.combinations(range(len(pooled)), na):
        chosen = set(picked)
        us.append(u_score([pooled[k] for k in picked], [pooled[k] for k in range(len(pooled)) if k not in chosen]))
    return us


def mann_whitney_p(a, b, max_splits=200_000):
    """One-sided p of U (pairs with a above b, ties ½) at least as large as observed, if the a + b members were
    exchangeable: exact, over every split of the pooled values into groups of len(a) and len(b), while there are
    at most max_splits of them (5 + 5 members: 252); beyond, the tie-corrected normal z's upper tail. Returns
    (p, exact). Small ensembles need the exact form: two members wholly above three have p = 1/10, where the
    normal tail says 0.042."""
    u_obs, z = mann_whitney(a, b)
    us = split_us(a, b, max_splits)
    if us is None:
        return 0.5 * math.erfc(z / math.sqrt(2.0)), False
    return sum(u >= u_obs - 1e-9 for u in us) / len(us), True


def two_sided_p(a, b, max_splits=200_000):
    """Two-sided p of U: twice the smaller tail, P(U >= observed) or P(U <= observed), from one enumeration (b
    above a in a split is n_a n_b - U, so the lower tail of U is b's upper one); whether it was enumerated."""
    u_obs, z = mann_whitney(a, b)
    us = split_us(a, b, max_splits)
    if us is None:
        tail = 0.5 * math.erfc(abs(z) / math.sqrt(2.0))
        return min(1.0, 2.0 * tail), False
    hi = sum(u >= u_obs - 1e-9 for u in us) / len(us)
    lo = sum(u <= u_obs + 1e-9 for u in us) / len(us)
    return min(1.0, 2.0 * min(hi, lo)), True


def report(ens, against, md):
    lines = []
    if md:
        lines.append("| ensemble | n | upstream (mm): mean ± sd, median, range | downstream (mm) | "
                     f"vs {against}: Δ up (SE; U, z, two-sided p) | Δ down (the same) |")
        lines.append("|---|---|---|---|---|---|")
    for name, e in ens.items():
        cells = []
        for side in SIDES:
            d = describe(e[side])
            cells.append(f"{d['mean']:.1f} ± {d['sd']:.1f}, {d['median']:.1f}, {d['min']:.1f}–{d['max']:.1f}")
        comp = []
        for side in SIDES:
            if name == against or against not in ens:
                comp.append("")
                continue
            diff, se = welch(e[side], ens[against][side])
            u, z = mann_whitney(e[side], ens[against][side])
            p, exact = two_sided_p(e[side], ens[against][side])
            nn = len(e[side]) * len(ens[against][side])
            # One member has no spread of its own, and a standard error from the other's alone overstates it.
            se_text = f"{diff / se:+.1f} SE" if min(len(e[side]), len(ens[against][side])) > 1 and se > 0 else "no SE"
            comp.append(f"{diff:+.1f} mm ({se_text}; U = {u:g} of {nn}, z = {z:+.1f}, "
                        f"p = {p:.2g}{'' if exact else ' normal'})")
        n = len(e["up"])
        if md:
            lines.append(f"| {name} | {n} | {cells[0]} | {cells[1]} | {comp[0]} | {comp[1]} |")
        else:
            lines.append(f"{name:10s} n = {n:2d}  up {cells[0]}  down {cells[1]}")
            for side, c in zip(SIDES, comp):
                if c:
                    lines.append(f"{'':10s} vs {against} {side}: {c}")
    return "\n".join(lines)


def main(argv):
    import argparse

    ap = argparse.ArgumentParser(prog="crack_ensemble.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--table", default=str(TABLE), help="the members' CSV (law, safety, up_mm, down_mm, session)")
    ap.add_argument("--no-table", action="store_true", help="only the ensembles given with --add")
    ap.add_argument("--until", type=float, default=None, metavar="T_S",
                    help="read the --add run folders at this time (s), as chao_metrics.py --until")
    ap.add_argument("--add", action="append", default=[], metavar="NAME=DIRS",
                    help="an ensemble from run folders, comma-separated")
    ap.add_argument("--against", default="mixed", help="the reference ensemble (default mixed, the deck default)")
    ap.add_argument("--markdown", action="store_true", help="print a markdown table")
    a = ap.parse_args(argv)
    if a.until is not None and not a.until > 0:
        script_args.refuse(f"crack_ensemble.py: --until {a.until}: expected a positive time in s")
    try:
        ens = {} if a.no_table else read_table(a.table)
    except (OSError, KeyError, ValueError) as e:
        script_args.refuse(f"crack_ensemble.py: --table {a.table}: {e} (a CSV with law, up_mm, down_mm)")
    for spec in a.add:
        name, sep, dirs = spec.partition("=")
        if not sep or not name or not dirs:
            script_args.refuse(f"crack_ensemble.py: --add {spec!r}: expected NAME=OUT_DIR[,OUT_DIR...]")
        try:
            ens[name] = from_runs([d for d in dirs.split(",") if d], a.until)
        except (OSError, KeyError, ValueError) as e:
            script_args.refuse(f"crack_ensemble.py: --add {name}: {e}")
    if a.against not in ens:
        script_args.refuse(f"crack_ensemble.py: --against {a.against!r}: not an ensemble ({', '.join(ens)})")
    print(report(ens, a.against, a.markdown))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
