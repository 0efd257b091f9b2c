#!/usr/bin/python3
"""scripts/validation/tie_energy.py on a checkpoint whose answers are known: seven ties written the way the solver
writes them (cohesive.tie_norm_qc_qmax_area_qu, tie_links_open, tie_work_J). Four opened by softening, with
W / G_c A = 1/(1 + q_u/q_c) at q_u = 0.1 q_c (twice) and at q_u = 0.5 q_c (the bounded tie held at insertion,
theory.md §6b) and 1 (never held); one live at 0.5, one dropped at 0.2, one without force (G_c A = 0, left
out). The figures must come back exactly: the counts, the median and mean, the shares held at insertion (3 of 4)
and whole (1 of 4), the sums. A folder without a checkpoint, a checkpoint without the ties' work, an unknown
option and no folder each exit 2.
Usage: test_tie_energy.py"""
import subprocess
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "validation" / "tie_energy.py"
sys.path.insert(0, str(SCRIPT.parent))
import tie_energy  # noqa: E402


def write(path, with_work=True):
    norm = np.array([2.0, 2.0, 4.0, 1.0, 1.0, 3.0, 0.0])
    qc = np.array([1e-6, 1e-6, 2e-6, 4e-6, 1e-6, 1e-6, 0.0])
    qu = np.array([0.1, 0.1, 0.5, 0.1, 0.1, 0.1, 0.1]) * np.where(qc > 0, qc, 1e-6)
    gca = 0.5 * norm * qc
    ratio = np.array([1 / 1.1, 1 / 1.1, 1 / 1.5, 1.0, 0.5, 0.2, 0.0])
    state = np.array([1, 1, 1, 1, 0, 2, 1])  # 1 opened, 0 live (W = 0.5 G_c A), 2 dropped (0.2); the last no force
    sc = np.stack([norm, qc, 0.5 * qc, np.full(7, 1e-6), qu], axis=1)
    links = np.stack([np.arange(7), np.arange(7) + 1, state], axis=1).astype(np.int64)
    with h5py.File(path, "w") as f:
        f["cohesive.tie_norm_qc_qmax_area_qu"] = sc
        f["cohesive.tie_links_open"] = links
        if with_work:
            f["cohesive.tie_work_J"] = (ratio * gca)[:, None]
    return gca, ratio


def main():
    fails = []
    with tempfile.TemporaryDirectory() as d:
        run = Path(d) / "run"
        run.mkdir()
        gca, ratio = write(run / "checkpoint.h5")
        rows = {r["state"]: r for r in tie_energy.summarise(*tie_energy.tie_table(run / "checkpoint.h5"))}
        o = rows.get("opened", {})
        expect = {"n": 4, "median": (1 / 1.1 + 1 / 1.1) / 2, "mean": (2 / 1.1 + 1 / 1.5 + 1.0) / 4,
                  "at_insertion_hold": 0.75, "whole": 0.25,
                  "work_J": float(sum(ratio[:4] * gca[:4])), "gca_J": float(sum(gca[:4]))}
        for k, v in expect.items():
            if k not in o or abs(o[k] - v) > 1e-12 * max(1.0, abs(v)):
                fails.append(f"opened {k}: {o.get(k)} != {v}")
        if rows.get("live", {}).get("n") != 1 or abs(rows["live"]["median"] - 0.5) > 1e-12:
            fails.append(f"live: {rows.get('live')}")
        if rows.get("dropped", {}).get("n") != 1 or abs(rows["dropped"]["median"] - 0.2) > 1e-12:
            fails.append(f"dropped: {rows.get('dropped')}")
        bad = Path(d) / "bad"
        bad.mkdir()
        write(bad / "checkpoint.h5", with_work=False)
        for args, what in (([str(Path(d) / "none")], "not found"), ([str(bad)], "no cohesive ties"),
                           ([str(run), "--frobnicate"], "unrecognized"), ([], "required")):
            p = subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True)
            if p.returncode != 2 or what not in p.stderr:
                fails.append(f"{args}: exit {p.returncode}, stderr {p.stderr.strip()[:120]!r}")
        p = subprocess.run([sys.executable, str(SCRIPT), str(run), "--markdown"], capture_output=True, text=True)
        if p.returncode != 0 or "| opened | 4 |" not in p.stdout:
            fails.append(f"--markdown: {p.returncode} {p.stdout[:200]!r}")
    for f in fails:
        print("FAIL:", f)
    print("tie_energy_synthetic:", "FAILED" if fails else "passed")
    sys.exit(1 if fails else 0)


if __name__ == "__main__":
    main()
