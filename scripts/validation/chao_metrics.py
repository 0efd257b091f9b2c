#!/usr/bin/python3
"""Crack numbers of Chao-tube runs, the way the experiments are described (reference_data.md §1c; issue 7):
for each side of the notch (upstream = towards the ignition end, downstream = away from it), the axial crack
length past the notch end, the circumferential extent of the crack on that side, whether it branched (ran
round the tube both ways from the notch line), whether the tube is severed on that side; the first break
after the front passed the notch; the mean tip speeds; the wall time and node-steps/s of the run.

    /usr/bin/python3 scripts/validation/chao_metrics.py OUT_DIR [OUT_DIR ...] [--json FILE] [--markdown]
                                                         [--until T_S]

Reads each OUT_DIR's resolved.toml, summary.json and crack_map.csv (detfrac run). Prints one line per run, or
a Markdown table with --markdown; --json writes the numbers of every run to FILE. --until T_S counts only the
links separated by T_S seconds (the crack numbers of an earlier moment of the same run); the joining ligaments
are then those of the last frame at or before T_S in ligament_history.csv (runs before session 25 have none:
the end's), a side counts as severed when its severance time (the first frame found so) is at or before T_S,
and the other ligaments and the tip speeds stay those of the run's end (summary.json holds them only there).
A frame is written at the first step at or past its time (0.59 ms ends at 0.5900075 ms), so "at or before
T_S" allows one time step (summary.json's dt_s): otherwise --until 0.00059 would read the 0.5 ms row.

Definitions (in the reference configuration, angles from the notch line in [-180, 180)):
  * the crack of a side: the broken links beyond that notch end (z below the notch start, or above its
    end) that belong to clusters touching the notch region (|z - z_c| <= notch half-length + one support),
    clusters as in crack_map.png (links within two spacings of each other);
  * axial length: how far those links reach past the notch end;
  * circumferential extent: the angular range they cover (the largest gap round the tube left out);
  * branched: that side's links reach at least BRANCH_DEG from the notch line on both sides of it
    (a crack that turns one way is helical; one that runs both ways has bifurcated);
  * severed: summary.json severed_upstream / severed_downstream (no chain of unbroken links from the wall
    behind the notch to that end ring), with the time of the first output frame found so (severed_*_time_s;
    the severance happened within one output.interval before it); in brackets in the table, the ligament:
    the fewest particles whose removal would sever that side (summary.json ligament_particles_*), the same
    through the uncracked wall alone (cohesive ties ignored, ligament_unbroken_particles_*), of the value on
    the uncracked tube (ligament_intact_particles_*);
  * remote cracks (JSON only): the clusters that touch no notch region, largest first, with their links, axial
    range, circumferential extent and first break (end cracks, or cracks where the tube bends as a beam).
"""
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import fracture  # noqa: E402

BRANCH_DEG = 30.0


def angular_extent_deg(th_rel):
    """Smallest arc (deg) containing all the angles: 360 minus the largest gap between sorted angles."""
    if len(th_rel) == 0:
        return 0.0
    a = np.sort(np.mod(th_rel, 360.0))
    gaps = np.diff(np.r_[a, a[0] + 360.0])
    return float(360.0 - gaps.max())


def front_at_notch_s(summary, info, out):
    """Time the detonation front passes the notch centre (s): from the gas run when there was one, else from
    the analytic load's CJ speed in resolved.toml (the front reaches z = 0 at t = 0 in both)."""
    g = summary.get("gas") or {}
    if g.get("notch_arrival_s") is not None and g.get("arrival_at_z0_s") is not None:
        return float(g["notch_arrival_s"]) - float(g["arrival_at_z0_s"])
    resolved = (out / "resolved.toml").read_text() if (out / "resolved.toml").exists() else ""
    u = fracture.deck_value(resolved, "load", "cj_speed")
    return info["zc"] / float(u) if isinstance(u, float) and u > 0 else None


def remote_cracks(cm, th, lab, notch_clusters):
    """The crack clusters that do not touch the notch region (cracks at a clamped end, or where the tube bends
    as a beam), largest first: links, axial range, circumferential extent and first break of each."""
    found = []
    for c in np.setdiff1d(np.unique(lab), notch_clusters):
        m = lab == c
        found.append({"links": int(m.sum()), "z_min_m": float(cm["z"][m].min()), "z_max_m": float(cm["z"][m].max()),
                      "circumferential_extent_deg": angular_extent_deg(th[m]), "first_break_s": float(cm["t"][m].min())})
    return sorted(found, key=lambda r: -r["links"])


def metrics(out, until_s=None):
    out = Path(out)
    info = fracture.run_info(out)
    summary = json.loads((out / "summary.json").read_text())
    fr = summary.get("fracture") or {}
    res = {
        "case": summary.get("case", out.name),
        "out": str(out),
        "nodes": summary.get("nodes"),
        "t_end_s": summary.get("t_end_s"),
        "wall_s": summary.get("wall_s"),
        "node_steps_per_s": summary.get("node_steps_per_s"),
        "threads": summary.get("threads"),
        "notch_length_m": info["ln"],
        "broken_links": fr.get("broken_links", 0),
        "severed": bool(fr.get("severed", False)),
        "severed_upstream": bool(fr.get("severed_upstream", False)),
        "severed_downstream": bool(fr.get("severed_downstream", False)),
        # The first output frame at which each side was found severed (None: not severed, or a run before
        # session 12); the severance happened within one output.interval before it.
        "severed_upstream_time_s": fr.get("severed_upstream_time_s"),
        "severed_downstream_time_s": fr.get("severed_downstream_time_s"),
        "free_particles": fr.get("free_particles", 0),
        # The narrowest ligament left between the wall behind the notch and each end, in particles, and its value
        # on the uncracked tube (summary.json; 0 = severed); None from runs before it was reported.
        "ligament_upstream": fr.get("ligament_particles_upstream"),
        "ligament_downstream": fr.get("ligament_particles_downstream"),
        "ligament_unbroken_upstream": fr.get("ligament_unbroken_particles_upstream"),
        "ligament_unbroken_downstream": fr.get("ligament_unbroken_particles_downstream"),
        "ligament_intact_upstream": fr.get("ligament_intact_particles_upstream"),
        "ligament_intact_downstream": fr.get("ligament_intact_particles_downstream"),
    }
    t_front = front_at_notch_s(summary, info, out)
    res["front_at_notch_s"] = t_front
    first = fr.get("first_break_time_s")
    res["first_break_after_front_s"] = (first - t_front) if first is not None and t_front is not None else None
    cm = fracture.read_crack_map(out) if (out / "crack_map.csv").exists() else None
    if cm is not None and until_s is not None:
        keep = cm["t"] <= until_s
        cm = {k: v[keep] for k, v in cm.items()}
        res["until_s"] = until_s
    # The frames of T_S are written within one step after it.
    frame_until_s = None if until_s is None else until_s * (1 + 1e-9) + float(summary.get("dt_s", 0.0))
    if until_s is not None and (out / "ligament_history.csv").exists():
        lh = np.genfromtxt(out / "ligament_history.csv", delimiter=",", names=True, ndmin=1)
        before = lh[lh["time_s"] <= frame_until_s]
        if len(before):
            res["ligament_upstream"] = int(before["ligament_upstream"][-1])
            res["ligament_downstream"] = int(before["ligament_downstream"][-1])
            res["ligament_time_s"] = float(before["time_s"][-1])
            res["ligament_unbroken_upstream"] = res["ligament_unbroken_downstream"] = None  # the end's only
    if until_s is not None:
        # Severed by T_S: the severance time (the first frame found so) at or before it.
        for side in ("upstream", "downstream"):
            t = res[f"severed_{side}_time_s"]
            if t is not None and t > frame_until_s:
                res[f"severed_{side}"] = False
                res[f"severed_{side}_time_s"] = None
    z0, z1 = info["zc"] - 0.5 * info["ln"], info["zc"] + 0.5 * info["ln"]
    res["remote_cracks"] = []
    for side in ("upstream", "downstream"):
        res[side] = {"axial_length_m": 0.0, "circumferential_extent_deg": 0.0, "branched": False,
                     "theta_min_deg": 0.0, "theta_max_deg": 0.0}
    speeds = []
    if cm is not None and len(cm["z"]):
        th = fracture.rel_deg(cm["theta"], info["th0_deg"])
        lab = fracture.clusters(cm["z"], th, info["rm"], 2 * info["spacing"])
        support = 2.5 * info["spacing"]
        near = np.abs(cm["z"] - info["zc"]) <= 0.5 * info["ln"] + support
        notch_clusters = np.unique(lab[near])
        on = np.isin(lab, notch_clusters)
        for side, mask, reach in (("upstream", on & (cm["z"] < z0), lambda z: z0 - z.min()),
                                  ("downstream", on & (cm["z"] > z1), lambda z: z.max() - z1)):
            if not mask.any():
                continue
            ts = th[mask]
            res[side] = {
                "axial_length_m": float(reach(cm["z"][mask])),
                "circumferential_extent_deg": angular_extent_deg(ts),
                "theta_min_deg": float(ts.min()),
                "theta_max_deg": float(ts.max()),
                "branched": bool(ts.min() <= -BRANCH_DEG and ts.max() >= BRANCH_DEG),
            }
        res["remote_cracks"] = remote_cracks(cm, th, lab, notch_clusters)
        for c in fr.get("cracks", []):
            if c.get("z_min_m", 1e9) <= z1 + support and c.get("z_max_m", -1e9) >= z0 - support:
                speeds.append((c.get("links", 0), c.get("tip_speed_mean_low_m_s", 0.0),
                               c.get("tip_speed_mean_high_m_s", 0.0)))
    if speeds:
        speeds.sort(reverse=True)
        res["tip_speed_upstream_m_s"], res["tip_speed_downstream_m_s"] = speeds[0][1], speeds[0][2]
    else:
        res["tip_speed_upstream_m_s"] = res["tip_speed_downstream_m_s"] = 0.0
    return res


def yn(b):
    return "yes" if b else "no"


def severed_cell(r, side):
    lig = r.get(f"ligament_{side}")
    t = r.get(f"severed_{side}_time_s")
    if r[f"severed_{side}"] and t is not None:
        return f"yes (by {1e3 * t:.2f} ms)"
    if lig is None or r[f"severed_{side}"]:
        return yn(r[f"severed_{side}"])
    unbroken = r.get(f"ligament_unbroken_{side}")
    if unbroken is None:  # --until with ligament_history.csv: the joining ligament of that moment only
        return f"no ({lig} of {r[f'ligament_intact_{side}']})"
    return f"no ({lig}, {unbroken} of {r[f'ligament_intact_{side}']})"


def row(r):
    us = r["first_break_after_front_s"]
    return (f"| {r['case']} | {r['nodes']:,} | {1e3 * r['notch_length_m']:.1f} | "
            f"{'—' if us is None else f'{1e6 * us:.0f}'} | "
            f"{1e3 * r['upstream']['axial_length_m']:.0f} / {1e3 * r['downstream']['axial_length_m']:.0f} | "
            f"{r['upstream']['circumferential_extent_deg']:.0f} / {r['downstream']['circumferential_extent_deg']:.0f} | "
            f"{yn(r['upstream']['branched'])} / {yn(r['downstream']['branched'])} | "
            f"{severed_cell(r, 'upstream')} / {severed_cell(r, 'downstream')} | "
            f"{r['tip_speed_upstream_m_s']:.0f} / {r['tip_speed_downstream_m_s']:.0f} | "
            f"{r['wall_s']:.0f} | {r['node_steps_per_s'] / 1e6:.2f} |")


HEADER = ("| run | particles | notch (mm) | first break after the front (µs) | axial crack past the notch, up / down (mm) "
          "| circumferential extent, up / down (°) | branched, up / down | severed, up / down (ligament, uncracked-wall ligament, of intact; particles) | mean tip speed, "
          "up / down (m/s) | wall (s) | node-steps/s (M) |\n|---|---|---|---|---|---|---|---|---|---|---|")


def main(argv):
    md = "--markdown" in argv
    js = argv[argv.index("--json") + 1] if "--json" in argv else None
    until = float(argv[argv.index("--until") + 1]) if "--until" in argv else None
    values = {js, argv[argv.index("--until") + 1] if "--until" in argv else None}
    outs = [a for a in argv if not a.startswith("--") and a not in values]
    if not outs:
        print(__doc__)
        return 2
    rows = []
    for o in outs:
        try:
            rows.append(metrics(o, until))
        except (OSError, ValueError, KeyError) as e:
            print(f"chao_metrics: {o}: {e}", file=sys.stderr)
            return 1
    if md:
        print(HEADER)
        for r in rows:
            print(row(r))
    else:
        for r in rows:
            print(json.dumps(r))
    if js:
        Path(js).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
