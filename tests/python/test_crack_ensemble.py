#!/usr/bin/python3
"""scripts/validation/crack_ensemble.py against answers worked by hand, and against the figures docs/validation.md
published from the regression ensembles.

- Welch: a = (1, 2, 3), b = (4, 5, 6): Δ = −3, s = 1 each, SE = √(2/3), Δ/SE = −3.674.
- Mann-Whitney without ties: the same a, b: U = 0, z = −4.5/√(9/12 · 7) = −1.964.
- With ties: a = (1, 1, 2), b = (1, 2, 2): U = 3 (each 1 of a ties one b, each pair 2 > 1 counts 1, 2 = 2 ½),
  ties Σ(t³ − t) = 48, var = 9/12 · (7 − 48/30) = 4.05, z = −1.5/√4.05 = −0.745.
- The shipped table gives session 40's published comparison of the two laws downstream (validation.md
  "Session 40": bounded 23.5 mm further than branch, 3.0 standard errors, U = 151 of 196, z = 2.4) and the
  two ensembles' means and sds (50.1 ± 9.1 / 66.4 ± 26.7, 43.2 ± 9.5 / 42.9 ± 12.4), and session 43's: the
  mixed law's fourteen 43.5 ± 8.8 / 49.8 ± 15.5, 16.6 mm (2.0 SE) shorter downstream than bounded, 1.3 SE
  from branch.
- The exact one-sided p of U (every split of the pooled members): two members wholly above three, 1/C(5, 2) =
  0.1; five above five, 1/252; a = (3, 4) against b = (1, 3), U = 3.5, and of the six splits of (1, 3, 3, 4)
  into two and two only the two that put (3, 4) in a reach 3.5, so p = 1/3; the reverse has U = 0.5, which no
  split goes below, so p = 1; beyond max_splits the tie-corrected normal tail ½ erfc(z/√2). Two-sided: twice
  the smaller one-sided p, so two wholly above three 0.2, either way round.
- --no-table with nothing added has no ensemble for --against, and --until 0, each exit 2.
- A malformed --add, an unknown --against and a missing table each exit 2.
Usage: test_crack_ensemble.py"""
import math
import subprocess
import sys
import tempfile
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "validation" / "crack_ensemble.py"
sys.path.insert(0, str(SCRIPT.parent))
import crack_ensemble as ce  # noqa: E402


def close(a, b, tol, what, fails):
    if not abs(a - b) <= tol:
        fails.append(f"{what}: {a} != {b}")


def main():
    fails = []
    d, se = ce.welch([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
    close(d, -3.0, 1e-12, "welch difference", fails)
    close(d / se, -3.0 / math.sqrt(2.0 / 3.0), 1e-12, "welch Δ/SE", fails)
    u, z = ce.mann_whitney([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
    close(u, 0.0, 0, "U without ties", fails)
    close(z, -4.5 / math.sqrt(9 / 12 * 7), 1e-12, "z without ties", fails)
    u, z = ce.mann_whitney([1.0, 1.0, 2.0], [1.0, 2.0, 2.0])
    close(u, 3.0, 0, "U with ties", fails)
    close(z, -1.5 / math.sqrt(4.05), 1e-12, "z with ties", fails)
    u_rev, z_rev = ce.mann_whitney([1.0, 2.0, 2.0], [1.0, 1.0, 2.0])
    close(u + u_rev, 9.0, 0, "U_a + U_b = n_a n_b", fails)
    close(z_rev, -z, 1e-12, "z antisymmetric", fails)
    for a, b, want in (([5.0, 6.0], [0.0, 1.0, 2.0], 0.1), ([5.0, 6.0, 7.0, 8.0, 9.0], [0.0, 1.0, 2.0, 3.0, 4.0], 1 / 252),
                       ([3.0, 4.0], [1.0, 3.0], 1 / 3), ([1.0, 3.0], [3.0, 4.0], 1.0)):
        p, exact = ce.mann_whitney_p(a, b)
        close(p, want, 1e-12, f"exact p of {a} against {b}", fails)
        if not exact:
            fails.append(f"{a} against {b}: not enumerated")
    p, exact = ce.mann_whitney_p([5.0, 6.0], [0.0, 1.0, 2.0], max_splits=1)
    close(p, 0.5 * math.erfc(3.0 / math.sqrt(3.0) / math.sqrt(2.0)), 1e-12, "normal tail beyond max_splits", fails)
    if exact:
        fails.append("max_splits = 1 still enumerated")

    for a, b in (([5.0, 6.0], [0.0, 1.0, 2.0]), ([0.0, 1.0, 2.0], [5.0, 6.0])):
        close(ce.two_sided_p(a, b)[0], 0.2, 1e-12, f"two-sided p of {a} against {b}", fails)
    close(ce.two_sided_p([3.0, 4.0], [1.0, 3.0])[0], 2 / 3, 1e-12, "two-sided p with a tie", fails)

    ens = ce.read_table(ce.TABLE)
    for name, (mu, su, md, sd) in {"bounded": (50.1, 9.1, 66.4, 26.7), "branch": (43.2, 9.5, 42.9, 12.4),
                                   "mixed": (43.5, 8.8, 49.8, 15.5)}.items():
        up, dn = ce.describe(ens[name]["up"]), ce.describe(ens[name]["down"])
        for got, want, what in ((up["mean"], mu, "up mean"), (up["sd"], su, "up sd"), (dn["mean"], md, "down mean"),
                                (dn["sd"], sd, "down sd")):
            close(got, want, 0.05, f"{name} {what}", fails)
        if up["n"] != 14:
            fails.append(f"{name}: {up['n']} members, not 14")
    d, se = ce.welch(ens["bounded"]["down"], ens["branch"]["down"])
    close(d, 23.5, 0.05, "session 40 downstream Δ", fails)
    close(d / se, 3.0, 0.05, "session 40 downstream Δ/SE", fails)
    u, z = ce.mann_whitney(ens["bounded"]["down"], ens["branch"]["down"])
    close(u, 151.0, 0, "session 40 downstream U", fails)
    close(z, 2.4, 0.05, "session 40 downstream z", fails)
    # Session 43: the mixed law's fourteen (the default's band) against the bounded and branch laws' fourteen.
    d, se = ce.welch(ens["bounded"]["down"], ens["mixed"]["down"])
    close(d, 16.6, 0.05, "session 43 bounded - mixed downstream Δ", fails)
    close(d / se, 2.0, 0.05, "session 43 bounded - mixed downstream Δ/SE", fails)
    d, se = ce.welch(ens["mixed"]["down"], ens["branch"]["down"])
    close(d / se, 1.3, 0.05, "session 43 mixed - branch downstream Δ/SE", fails)

    with tempfile.TemporaryDirectory() as tmp:
        for args in (["--add", "nodirs"], ["--against", "nosuchlaw"], ["--table", str(Path(tmp) / "none.csv")],
                     ["--no-table"], ["--until", "0"]):
            p = subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True)
            if p.returncode != 2 or not p.stderr.strip():
                fails.append(f"{args}: exit {p.returncode}, stderr {p.stderr!r}")
    for f in fails:
        print("FAIL", f)
    print("crack_ensemble: " + ("ok" if not fails else f"{len(fails)} failures"))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
