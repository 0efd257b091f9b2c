#!/usr/bin/python3
"""scripts/validation/ligament_history.py on two synthetic runs whose ligament histories are written by hand
(rows a few ns past each 0.1 ms, as the solid's steps put them): the value at a time must be the last row at or
before it, "—" before the first row and past the last; "standing since" the time of the last fall; a side
severed from its first row at 0; the picture a PNG; bad --at exit 2, a missing folder exit 1. With --ensemble,
runs sharing a label are one ensemble: per time the members that reached it, the severed count and the median
and range, and at the last rows the members standing (cracked, unsevered, unchanged for the window), worked out
by hand from the rows below. With --against E, B against E per side by Mann-Whitney: at 0.2 ms B's one member
(0 / 20) lies below both of E's (200 / 250 and 288 / 288), U = 2 of 2, and of the three ways to pick one of the
three pooled values only B's own reaches 2, so p = 1/3; an --against label not given, or --against without
--ensemble, exits 2.
Usage: test_ligament_history.py"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "validation" / "ligament_history.py"
sys.path.insert(0, str(SCRIPT.parent))
import ligament_history as lh  # noqa: E402


def write_run(out, rows, intact=288):
    out.mkdir()
    (out / "ligament_history.csv").write_text(
        "time_s,ligament_upstream,ligament_downstream\n" + "".join(f"{t!r},{u},{d}\n" for t, u, d in rows))
    (out / "summary.json").write_text(json.dumps({"fracture": {
        "ligament_intact_particles_upstream": intact, "ligament_intact_particles_downstream": intact}}))


def main():
    fails = []

    def check(name, got, want):
        ok = got == want
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {got!r} (expected {want!r})")
        if not ok:
            fails.append(name)

    eps = 3.7e-9  # the step past each interval's multiple
    a_rows = [(1.0e-4 + eps, 288, 288), (2.0e-4 + eps, 200, 250), (3.0e-4 + eps, 150, 250),
              (4.0e-4 + eps, 150, 240), (4.5e-4 + eps, 150, 240)]
    b_rows = [(1.0e-4 + eps, 100, 50), (2.0e-4 + eps, 0, 20), (3.0e-4 + eps, 0, 20)]
    with tempfile.TemporaryDirectory() as d:
        a, b = Path(d) / "a", Path(d) / "b"
        write_run(a, a_rows)
        write_run(b, b_rows, intact=144)
        ra, rb = lh.load(str(a)), lh.load(f"{b}=run B")
        check("label from DIR=LABEL", rb["label"], "run B")
        check("value at a row's nominal time (0.2 ms)", lh.value_at(ra["t_s"], ra["up"], 2.0e-4), 200)
        check("value between rows (0.25 ms)", lh.value_at(ra["t_s"], ra["down"], 2.5e-4), 250)
        check("value before the first row", lh.value_at(ra["t_s"], ra["up"], 0.5e-4), None)
        check("value at the last row", lh.value_at(ra["t_s"], ra["up"], 4.5e-4), 150)
        check("value past the last row", lh.value_at(ra["t_s"], ra["up"], 5.0e-4), None)
        check("upstream standing since its last fall", lh.standing_since(ra["t_s"], ra["up"]), 3.0e-4 + eps)
        check("downstream standing since its last fall", lh.standing_since(ra["t_s"], ra["down"]), 4.0e-4 + eps)
        check("never changed: the first row", lh.standing_since(np.array([1e-4, 2e-4]), np.array([5, 5])), 1e-4)
        check("severed at the first row at 0", lh.severed_at(rb["t_s"], rb["up"]), 2.0e-4 + eps)
        check("not severed", lh.severed_at(rb["t_s"], rb["down"]), None)
        md = lh.markdown([ra, rb], [0.1, 0.3, 0.5])
        lines = md.splitlines()
        check("table row of a", lines[2], "| a | 288 / 288 | 150 / 250 | — / — | 0.450 (150 / 240) | 0.300 / 0.400 |")
        check("table row of b", lines[3], "| run B | 100 / 50 | 0 / 20 | — / — | 0.300 (0 / 20) | severed 0.200 / 0.200 |")
        c = Path(d) / "c"
        write_run(c, [(1.0e-4 + eps, 288, 288), (2.0e-4 + eps, 288, 288)])  # never cracks
        rc = lh.load(f"{c}=E")
        ra_e = dict(ra, label="E")
        rows = lh.ensemble_rows([ra_e, rb, rc], [0.2, 0.3], 0.1)
        check("ensemble rows: two ensembles, two times and a last row each", len(rows), 6)
        e02, e03, elast, b03, blast = rows[0], rows[1], rows[2], rows[4], rows[5]
        check("E at 0.2 ms: both members there", (e02["label"], e02["reached"], e02["n"]), ("E", 2, 2))
        check("E at 0.2 ms upstream median, range", (e02["up_median"], e02["up_lo"], e02["up_hi"]), (244.0, 200, 288))
        check("E at 0.2 ms downstream median", e02["down_median"], 269.0)
        check("E at 0.3 ms: c has not got there", (e03["reached"], e03["up_median"]), (1, 150.0))
        check("E last rows: medians", (elast["up_median"], elast["down_median"]), (219.0, 264.0))
        check("E standing: a upstream (0.15 ms >= 0.1), not c (intact), not a downstream (0.05)",
              (elast["up_standing"], elast["down_standing"]), (1, 0))
        check("B at 0.3 ms: upstream severed", (b03["up_severed"], b03["down_severed"]), (1, 0))
        check("B standing: downstream (20 of 144 for 0.1 ms), not the severed upstream",
              (blast["up_standing"], blast["down_standing"]), (0, 1))
        emd = lh.ensemble_markdown(rows, 0.1).splitlines()
        check("ensemble table row E 0.3 ms", emd[3], "| E | 0.3 | 1 of 2 | 0 severed; 150 [150–150] | 0 severed; 250 [250–250] |")
        check("ensemble table last row of B", emd[7],
              "| run B | last row (0.300) | 1 of 1 | 1 severed; 0 [0–0]; 0 standing ≥ 0.1 ms | "
              "0 severed; 20 [20–20]; 1 standing ≥ 0.1 ms |")
        comp = lh.compare_rows([ra_e, rb, rc], [0.2], "E")
        check("--against: B against E at 0.2 ms and at the last rows", [(r["label"], r["t_ms"]) for r in comp],
              [("run B", 0.2), ("run B", None)])
        check("B nearer severance than E at 0.2 ms, both sides",
              [(comp[0][f"{s}_u"], comp[0][f"{s}_n"], comp[0][f"{s}_n_ref"]) for s in ("up", "down")],
              [(2.0, 1, 2), (2.0, 1, 2)])
        check("its exact p", (comp[0]["up_p"], comp[0]["up_p_exact"]), (1 / 3, True))
        check("last rows (B 0 / 20; E 150 / 240 and 288 / 288): U", (comp[1]["up_u"], comp[1]["down_u"]), (2.0, 2.0))
        check("--against table row", lh.compare_markdown(comp).splitlines()[2],
              "| run B | E | 0.2 | U = 2 of 2 (1 × 2); p = 0.333 | U = 2 of 2 (1 × 2); p = 0.333 |")
        for args, what in (([f"{a}=E", "--ensemble", "--against", "F"], "an --against label not given"),
                           ([f"{a}=E", "--against", "E"], "--against without --ensemble")):
            r = subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True)
            check(f"{what} exits 2 and names the option", (r.returncode, "--against" in r.stderr), (2, True))
        r = subprocess.run([sys.executable, str(SCRIPT), f"{a}=E", f"{c}=E", "--ensemble", "--at", "0.2"],
                           capture_output=True, text=True)
        check("--ensemble JSON: a row per time and a last row", len(r.stdout.splitlines()), 2)
        r = subprocess.run([sys.executable, str(SCRIPT), str(a), "--ensemble", "--arrest-window", "0"],
                           capture_output=True, text=True)
        check("--arrest-window 0 exits 2", r.returncode, 2)
        png = Path(d) / "lig.png"
        r = subprocess.run([sys.executable, str(SCRIPT), str(a), str(b), "--png", str(png)], capture_output=True,
                           text=True)
        check("exit code with --png", r.returncode, 0)
        check("PNG written", png.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", True)
        check("one JSON row per run", len([x for x in r.stdout.splitlines() if x.startswith("{")]), 2)
        r = subprocess.run([sys.executable, str(SCRIPT), str(a), "--at", "1,x"], capture_output=True, text=True)
        check("bad --at exits 2", r.returncode, 2)
        check("bad --at names the option", "--at 1,x" in r.stderr, True)
        r = subprocess.run([sys.executable, str(SCRIPT), str(Path(d) / "none")], capture_output=True, text=True)
        check("missing folder exits 1", r.returncode, 1)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
