#!/usr/bin/python3
"""Fracture pictures of a detfrac run (DESIGN.md "report"), made from crack_map.csv, summary.json,
resolved.toml and particles.pvd. Needs Debian's python3-matplotlib and python3-numpy; the 3D view uses
ParaView's pvbatch (python3-paraview) when it can render — on $DISPLAY, else on a private Xvfb (xvfb),
else under xvfb-run, else offscreen — and matplotlib's mplot3d otherwise. Called by report.py; alone:
    /usr/bin/python3 scripts/plots/fracture.py OUT_DIR [--backend auto|pvbatch|matplotlib]
Writes into OUT_DIR:
  crack_map.png     the broken links unrolled (angle from the notch line against z), coloured by the time
                    they broke, over the whole tube and zoomed on the cracks, with the notch slot outlined;
  crack_growth.png  per crack (cluster of broken links): axial extent (lowest and highest z broken so far)
                    against time with the Rayleigh-speed slope for comparison, circumferential extent, and
                    the number of broken links (only when some link broke);
  tube_3d.png       the deformed tube around the notch (true scale) coloured by effective stress, at four
                    times from the first break (or over the run when nothing broke), seen from the notch side."""
import contextlib
import json
import math
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from detfrac_vtu import read_pvd, read_vtu  # noqa: E402

RAYLEIGH_DEFAULT_M_S = 2875.0  # Al 6061-T6, Viktorov's approximation (solid.cpp)
VIEW_AZIMUTH_DEG = 30.0  # the 3D camera looks at the notch from this far round the tube axis
MAX_POINTS_MPL = 60000  # per panel of the matplotlib 3D fallback
CMAP, PV_PRESET = "turbo", "Turbo"  # the same colour map in matplotlib and ParaView
plt.rcParams.update({"font.size": 11, "axes.titlesize": 12, "axes.labelsize": 11})


# ---------------------------------------------------------------------------------------------- inputs
def deck_value(resolved, section, key):
    """One SI value from resolved.toml (report.py's reader; imported lazily so each script runs alone)."""
    from report import deck_value as dv

    return dv(resolved, section, key)


def _bool(v):
    return v is True or (isinstance(v, str) and v.strip().lower() == "true")


def run_info(out):
    """Tube, notch, time and fracture figures of a run, in SI (angles of the notch in degrees)."""
    resolved = (out / "resolved.toml").read_text() if (out / "resolved.toml").exists() else ""

    def num(section, key, default):
        v = deck_value(resolved, section, key)
        return float(v) if isinstance(v, float) else default

    info = {
        "ri": num("tube", "inner_radius", 0.01975),
        "h": num("tube", "wall_thickness", 0.00089),
        "L": num("tube", "length", 0.914),
        "spacing": num("particles", "spacing", 1.5e-3),
        "t_end": num("time", "end", None),
        "notch": _bool(deck_value(resolved, "notch", "enabled") or "true"),  # missing key: the default, on
        "zc": num("notch", "z_center", None),
        "ln": num("notch", "length", 0.0),
        "w": num("notch", "width", 0.0),
        "depth": num("notch", "depth", 0.0),
        "th0_deg": math.degrees(num("notch", "theta", 0.0)),
    }
    info["rm"] = info["ri"] + 0.5 * info["h"]
    if info["zc"] is None:
        info["zc"] = 0.5 * info["L"]
    summary = {}
    if (out / "summary.json").exists():
        try:
            summary = json.loads((out / "summary.json").read_text())
        except ValueError:
            summary = {}
    info["case"] = summary.get("case", out.name)
    info["fracture"] = summary.get("fracture") if isinstance(summary.get("fracture"), dict) else None
    if info["t_end"] is None and "t_end_s" in summary:
        info["t_end"] = float(summary["t_end_s"])
    fr = info["fracture"] or {}
    info["c_R"] = float(fr.get("rayleigh_speed_m_s") or RAYLEIGH_DEFAULT_M_S)
    return info


_CRACK_MAPS = {}


def read_crack_map(out):
    """Broken links as arrays z (m), theta (deg, absolute, [0, 360)), r (m), t (s), sorted by time; read once
    per file version (the three pictures share it)."""
    path = out / "crack_map.csv"
    key = (str(path.resolve()), path.stat().st_mtime_ns)
    if key not in _CRACK_MAPS:
        _CRACK_MAPS[key] = _read_crack_map(path)
    return _CRACK_MAPS[key]


def _read_crack_map(path):
    lines = path.read_text().strip().splitlines()
    head = [h.strip() for h in lines[0].split(",")] if lines else []
    need = ("z_m", "theta_deg", "r_m", "time_s")
    if any(k not in head for k in need):
        raise ValueError(f"{path}: expected columns {','.join(need)}, found {','.join(head)}")
    if len(lines) > 1:
        d = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    else:
        d = np.zeros((0, len(head)))
    cols = {k: d[:, head.index(k)] for k in need}
    order = np.argsort(cols["time_s"], kind="stable")
    return {"z": cols["z_m"][order], "theta": cols["theta_deg"][order], "r": cols["r_m"][order],
            "t": cols["time_s"][order]}


def rel_deg(theta_deg, th0_deg):
    """Angle from the notch line, in [-180, 180)."""
    return (np.asarray(theta_deg) - th0_deg + 180.0) % 360.0 - 180.0


def clusters(z, th_rel_deg, rm, d):
    """Groups broken links whose reference midpoints lie within about d of each other on the unrolled wall
    (cells of size d joined to their 8 neighbours, periodic round the tube). Labels 0, 1, ... by size."""
    n = len(z)
    if n == 0:
        return np.zeros(0, int)
    n_th = max(1, int(2 * math.pi * rm / d))
    ci = np.floor(z / d).astype(np.int64)
    cj = np.floor((th_rel_deg + 180.0) / 360.0 * n_th).astype(np.int64) % n_th
    cells, inv = np.unique(np.c_[ci, cj], axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    index = {(int(a), int(b)): k for k, (a, b) in enumerate(cells)}
    parent = list(range(len(cells)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for k, (a, b) in enumerate(cells):
        for da in (-1, 0, 1):
            for db in (-1, 0, 1):
                m = index.get((int(a) + da, (int(b) + db) % n_th))
                if m is not None:
                    ra, rb = find(k), find(m)
                    if ra != rb:
                        parent[ra] = rb
    root = np.array([find(k) for k in range(len(cells))])[inv]
    uniq, lab, counts = np.unique(root, return_inverse=True, return_counts=True)
    rank = np.empty(len(uniq), int)
    rank[np.argsort(-counts, kind="stable")] = np.arange(len(uniq))
    return rank[lab.reshape(-1)]


def main_cracks(labels, min_fraction=0.02, min_links=5):
    """Cluster labels big enough to show on their own (the rest are stray links)."""
    if len(labels) == 0:
        return []
    counts = np.bincount(labels)
    keep = [k for k in range(len(counts)) if counts[k] >= max(min_links, min_fraction * len(labels))]
    return keep or [0]


def zoom_window(info, cm, labels):
    """z window (m) around the cracks (broken-link extent plus a margin) or around the notch."""
    zc, ln = info["zc"], info["ln"] if info["notch"] else 0.0
    lo, hi = zc - 0.5 * ln, zc + 0.5 * ln
    if len(cm["z"]):
        sel = np.isin(labels, main_cracks(labels))
        lo, hi = min(lo, cm["z"][sel].min()), max(hi, cm["z"][sel].max())
        margin = max(8e-3, 0.15 * (hi - lo))
    else:
        margin = max(ln, 20e-3)
    return max(0.0, lo - margin), min(info["L"], hi + margin)


def summary_title(info, n_links):
    fr = info["fracture"]
    if n_links == 0:
        return f"{info['case']}: no broken links"
    parts = [f"{info['case']}: {n_links:,} broken links"]
    if fr:
        if "cracks" in fr:
            parts.append(f"{len(fr['cracks'])} crack{'s' if len(fr['cracks']) != 1 else ''}")
        if "severed" in fr:
            parts.append("tube SEVERED" if fr["severed"] else "not severed")
        if fr.get("first_break_time_s") is not None:
            parts.append(f"first break {1e6 * fr['first_break_time_s']:.1f} µs")
    return ", ".join(parts)


# ------------------------------------------------------------------------------------------- crack map
def _draw_notch(ax, info, label=True):
    if not info["notch"] or info["ln"] <= 0:
        return
    z1, z2 = 1e3 * (info["zc"] - 0.5 * info["ln"]), 1e3 * (info["zc"] + 0.5 * info["ln"])
    true_w = math.degrees(info["w"] / (info["ri"] + info["h"]))  # slot width as an angle at the outer surface
    hw = max(0.5 * true_w, 1.5)
    lab = None
    if label:
        lab = f"notch {1e3 * info['ln']:.1f} mm long, {1e3 * info['depth']:.2f} mm deep, {1e3 * info['w']:.2f} mm wide"
        if hw > 0.5 * true_w:
            lab += " (width not to scale)"
    ax.add_patch(plt.Rectangle((z1, -hw), z2 - z1, 2 * hw, fc="none", ec="k", lw=2.2, zorder=4, label=lab))


def crack_map_picture(out, info=None):
    info = info or run_info(out)
    cm = read_crack_map(out)
    th = rel_deg(cm["theta"], info["th0_deg"])
    labels = clusters(cm["z"], th, info["rm"], 2.0 * info["spacing"])
    n = len(cm["z"])
    zlo, zhi = zoom_window(info, cm, labels)
    fig = plt.figure(figsize=(13, 9.5))
    gs = fig.add_gridspec(2, 2, height_ratios=[1, 2.6], width_ratios=[40, 1], hspace=0.35, wspace=0.16)
    a_full, a_zoom, cax = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[1, 0]), fig.add_subplot(gs[:, 1])
    t_us = 1e6 * cm["t"]
    vmin = float(t_us.min()) if n else 0.0
    vmax = float(t_us.max()) if n else 1e6 * (info["t_end"] or 1.0)
    if vmax <= vmin:
        vmax = vmin + 1.0
    sc = None
    for ax, size in ((a_full, 4), (a_zoom, 9)):
        if n:
            sc = ax.scatter(1e3 * cm["z"], th, c=t_us, s=size, cmap="viridis", vmin=vmin, vmax=vmax, lw=0,
                            rasterized=True, zorder=3)
        ax.set_ylim(-180, 180)
        ax.set_yticks(np.arange(-180, 181, 90 if ax is a_full else 45))
        ax.axhline(0, color="0.6", lw=0.6, ls=":", zorder=1)
        ax.grid(alpha=0.25)
        ax.set_ylabel("θ − θ_notch (deg)")
    _draw_notch(a_full, info, label=False)
    _draw_notch(a_zoom, info, label=True)
    a_full.set_xlim(0, 1e3 * info["L"])
    a_full.axvspan(1e3 * zlo, 1e3 * zhi, color="tab:orange", alpha=0.12, lw=0, label="zoomed below")
    a_full.set_xlabel("z from the upstream (ignition-side) end (mm)")
    a_full.set_title("whole tube, unrolled (reference configuration)")
    a_full.annotate("detonation", xy=(0.16, 1.03), xytext=(0.02, 1.03), xycoords="axes fraction",
                    textcoords="axes fraction", va="center", fontsize=10,
                    arrowprops=dict(arrowstyle="->", lw=1.5))
    a_full.legend(loc="lower right", fontsize=9)
    a_zoom.set_xlim(1e3 * zlo, 1e3 * zhi)
    a_zoom.set_xlabel("z (mm)")
    a_zoom.set_title("zoom on the cracks: each dot a broken link (link midpoint, all layers)" if n
                     else "zoom on the notch")
    sec = a_zoom.secondary_yaxis("right", functions=(lambda d: d * math.pi / 180 * 1e3 * info["rm"],
                                                     lambda s: s / (1e3 * info["rm"]) * 180 / math.pi))
    sec.set_ylabel("arc length at mean radius (mm)")
    fr = info["fracture"] or {}
    tips = [(c.get(k), i) for i, c in enumerate(fr.get("cracks", []) or []) for k in ("tip_low_m", "tip_high_m")]
    tips = [(p, i) for p, i in tips if isinstance(p, (list, tuple)) and len(p) == 3]
    if tips:
        tz = np.array([1e3 * p[2] for p, _ in tips])
        tt = rel_deg([math.degrees(math.atan2(p[1], p[0])) for p, _ in tips], info["th0_deg"])
        a_zoom.scatter(tz, tt, marker="X", s=90, c="w", edgecolors="crimson", linewidths=1.6, zorder=6,
                       label="crack tips (summary.json)")
    if n:
        for k in main_cracks(labels)[:8]:
            m = labels == k
            top = th[m].max()
            a_zoom.text(1e3 * np.median(cm["z"][m]), min(top + 8, 168), f"crack {k + 1}: {m.sum():,} links",
                        ha="center", va="bottom", fontsize=9, color="0.15",
                        bbox=dict(fc="w", ec="0.7", alpha=0.85, boxstyle="round,pad=0.2"), zorder=7)
    else:
        a_zoom.text(0.5, 0.85, "no broken links", transform=a_zoom.transAxes, ha="center", fontsize=14, color="0.3")
    if a_zoom.get_legend_handles_labels()[0]:
        a_zoom.legend(loc="lower right", fontsize=9, framealpha=0.9)
    if sc is not None:
        fig.colorbar(sc, cax=cax, label="time the link broke (µs)")
    else:
        cax.set_axis_off()
    fig.suptitle(summary_title(info, n), fontsize=14)
    fig.savefig(out / "crack_map.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out / "crack_map.png"


# ---------------------------------------------------------------------------------------- crack growth
def _tip_speed(t, front):
    """Mean speed of a crack tip over its advance (10 % to 90 % of the total), m/s; None if it hardly moved."""
    adv = np.abs(front - front[0])
    total = adv[-1]
    if total < 1e-3:
        return None
    i10, i90 = np.searchsorted(adv, 0.1 * total), np.searchsorted(adv, 0.9 * total)
    dt = t[i90] - t[i10]
    return 0.8 * total / dt if dt > 0 else None


def crack_growth_picture(out, info=None):
    info = info or run_info(out)
    cm = read_crack_map(out)
    n = len(cm["z"])
    if n == 0:
        return None
    th = rel_deg(cm["theta"], info["th0_deg"])
    labels = clusters(cm["z"], th, info["rm"], 2.0 * info["spacing"])
    show = main_cracks(labels)[:6]
    c_R = info["c_R"]
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(11, 11), sharex=True, gridspec_kw={"height_ratios": [2.2, 1.2, 1]})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    t_end_us = 1e6 * (info["t_end"] or cm["t"].max())
    bin_deg = max(math.degrees(info["spacing"] / info["rm"]), 0.5)
    rayleigh_drawn = False
    for k in show:
        m = labels == k
        t, z, tk = 1e6 * cm["t"][m], 1e3 * cm["z"][m], th[m]
        col = colours[k % len(colours)]
        zmin, zmax = np.minimum.accumulate(z), np.maximum.accumulate(z)
        ts = np.r_[t, t_end_us]
        lo, hi = np.r_[zmin, zmin[-1]], np.r_[zmax, zmax[-1]]
        a1.fill_between(ts, lo, hi, step="post", color=col, alpha=0.15, lw=0)
        parts = []
        for name, front in (("upper", zmax), ("lower", zmin)):
            v = _tip_speed(1e-6 * t, 1e-3 * front)
            parts.append(f"{name} tip {v:.0f} m/s" if v is not None else f"{name} tip static")
        a1.step(ts, hi, where="post", color=col, lw=2,
                label=f"crack {k + 1} ({m.sum():,} links), mean over 10–90 % of the advance: " + ", ".join(parts))
        a1.step(ts, lo, where="post", color=col, lw=2, ls="--")
        # Rayleigh slope from where each tip started
        for front, sgn in ((zmax, 1), (zmin, -1)):
            tt = np.array([t[0], t_end_us])
            zz = front[0] + sgn * 1e-3 * c_R * (tt - t[0])  # mm (c_R in m/s = mm/ms = 1e-3 mm/µs)
            a1.plot(tt, zz, color="0.35", lw=1, ls=":",
                    label=None if rayleigh_drawn else f"Rayleigh speed c_R = {c_R:.0f} m/s (slope)")
            rayleigh_drawn = True
        # circumferential extent: angular bins touched by links broken so far
        nb = int(math.ceil(360.0 / bin_deg))
        b = np.floor((tk + 180.0) / 360.0 * nb).astype(int) % nb
        _, idx = np.unique(b, return_index=True)  # the first link (in time) to reach each bin
        first = np.zeros(len(b), bool)
        first[idx] = True
        ext = np.cumsum(first) * (360.0 / nb)
        a2.step(ts, np.r_[ext, ext[-1]], where="post", color=col, lw=2, label=f"crack {k + 1}")
        a3.step(ts, np.r_[np.arange(1, m.sum() + 1), m.sum()], where="post", color=col, lw=2, label=f"crack {k + 1}")
    a3.step(np.r_[1e6 * cm["t"], t_end_us], np.r_[np.arange(1, n + 1), n], where="post", color="k", lw=1.2,
            label="all broken links")
    if info["notch"] and info["ln"] > 0:
        for zn in (info["zc"] - 0.5 * info["ln"], info["zc"] + 0.5 * info["ln"]):
            a1.axhline(1e3 * zn, color="k", lw=0.8, alpha=0.6)
        a1.text(0.995, 1e3 * (info["zc"] + 0.5 * info["ln"]), "notch ends", va="bottom", ha="right", fontsize=9,
                transform=a1.get_yaxis_transform())
    zsel = np.isin(labels, show)
    zl, zh = 1e3 * cm["z"][zsel].min(), 1e3 * cm["z"][zsel].max()
    if info["notch"]:
        zl, zh = min(zl, 1e3 * (info["zc"] - 0.5 * info["ln"])), max(zh, 1e3 * (info["zc"] + 0.5 * info["ln"]))
    pad = max(5.0, 0.15 * (zh - zl))
    a1.set_ylim(zl - pad, zh + pad)
    a1.set_ylabel("z of the crack's ends (mm)")
    a1.set_title("axial extent: highest (solid) and lowest (dashed) z broken so far; slope = tip speed")
    a1.legend(fontsize=9, loc="upper left")
    a1.grid(alpha=0.3)
    a2.axhline(360, color="k", lw=0.8, ls="--")
    a2.text(0.995, 360, "full circumference", va="bottom", ha="right", fontsize=9, transform=a2.get_yaxis_transform())
    a2.set_ylim(0, 400)
    a2.set_yticks([0, 90, 180, 270, 360])
    a2.set_ylabel("circumferential\nextent (deg)")
    a2.grid(alpha=0.3)
    if len(show) > 1:
        a2.legend(fontsize=9, loc="upper left")
    a3.set_ylabel("broken links")
    a3.set_xlabel("time (µs)")
    a3.grid(alpha=0.3)
    a3.legend(fontsize=9, loc="upper left")
    t0 = 1e6 * cm["t"].min()
    a3.set_xlim(max(0.0, t0 - 0.05 * (t_end_us - t0)), t_end_us)
    fr = info["fracture"] or {}
    notes = [f"crack {i + 1}: {c.get('links', '?'):,} links, fastest tip {c['tip_speed_max_m_s']:.0f} m/s"
             for i, c in enumerate(fr.get("cracks", []) or []) if isinstance(c.get("tip_speed_max_m_s"), (int, float))]
    if notes:
        a1.text(0.99, 0.5, "summary.json\n" + "\n".join(notes[:6]), transform=a1.transAxes, ha="right", va="center",
                fontsize=9, bbox=dict(fc="w", ec="0.7", alpha=0.9))
    fig.suptitle(summary_title(info, n), fontsize=14)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(out / "crack_growth.png", dpi=110)
    plt.close(fig)
    return out / "crack_growth.png"


# ------------------------------------------------------------------------------------------- 3D view
def _effective_stress(snap):
    f = snap["fields"]
    if "effective_stress" in f:
        return f["effective_stress"][:, 0].astype(np.float64)
    if "stress" in f:
        sx, sy, sz, txy, tyz, txz = f["stress"].astype(np.float64).T
        return np.sqrt(0.5 * ((sx - sy) ** 2 + (sy - sz) ** 2 + (sz - sx) ** 2) + 3 * (txy**2 + tyz**2 + txz**2))
    return None


def _pick_snapshots(series, t_first_break):
    """Four snapshots: from the first break to the end when something broke, else evenly over the run
    (t = 0 left out: it shows the undeformed tube)."""
    times = np.array([t for t, _ in series])
    t_last = times[-1]
    if t_first_break is not None and t_first_break < t_last:
        i0 = int(np.searchsorted(times, t_first_break))
        targets = [times[i0] + k * (t_last - times[i0]) / 3 for k in range(4)]
    else:
        targets = [k * t_last / 4 for k in range(1, 5)]
    idx = sorted({int(np.argmin(np.abs(times - tt))) for tt in targets})
    return [series[i] for i in idx]


def _view_frame(th0_deg):
    """Unit vectors: toward the camera (from the tube axis), screen up, screen right (= +z); right-handed
    (right × up = toward), so the picture is not mirrored."""
    a = math.radians(th0_deg + VIEW_AZIMUTH_DEG)
    toward = np.array([math.cos(a), math.sin(a), 0.0])
    up = np.array([math.sin(a), -math.cos(a), 0.0])
    return toward, up, np.array([0.0, 0.0, 1.0])


def _write_legacy_vtk(path, pts, val):
    """Points with one scalar (effective stress, MPa) as a binary legacy VTK poly data file."""
    n = len(pts)
    with open(path, "wb") as f:
        f.write(f"# vtk DataFile Version 3.0\ndetfrac\nBINARY\nDATASET POLYDATA\nPOINTS {n} float\n".encode())
        f.write(np.asarray(pts, ">f4").tobytes())
        f.write(f"\nVERTICES {n} {2 * n}\n".encode())
        f.write(np.c_[np.ones(n, ">i4"), np.arange(n, dtype=">i4")].astype(">i4").tobytes())
        f.write(f"\nPOINT_DATA {n}\nSCALARS effective_stress_MPa float 1\nLOOKUP_TABLE default\n".encode())
        f.write(np.asarray(val, ">f4").tobytes())
        f.write(b"\n")


PVBATCH_SCRIPT = r'''
import json, sys
from paraview.simple import *
cfg = json.load(open(sys.argv[1]))
view = CreateView("RenderView")
view.ViewSize = cfg["size"]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
lut = GetColorTransferFunction("effective_stress_MPa")
lut.ApplyPreset(cfg["preset"], True)
lut.AutomaticRescaleRangeMode = "Never"
lut.RescaleTransferFunction(cfg["vmin"], cfg["vmax"])
for fr in cfg["frames"]:
    src = LegacyVTKReader(FileNames=[fr["vtk"]])
    d = Show(src, view)
    d.SetRepresentationType("Points")
    d.RenderPointsAsSpheres = 1
    d.PointSize = cfg["point_px"]  # the sphere's diameter, in pixels of this parallel view
    d.Ambient, d.Diffuse = 0.3, 0.75  # brighter than the default, so the colours read against the colour bar
    ColorBy(d, ("POINTS", "effective_stress_MPa"))
    d.LookupTable = lut
    lut.RescaleTransferFunction(cfg["vmin"], cfg["vmax"])  # ColorBy fits the range to this frame; undo that
    d.SetScalarBarVisibility(view, False)
    Render(view)  # the first render of a view resets its camera; set ours after it
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = cfg["focal"]
    view.CameraPosition = cfg["position"]
    view.CameraViewUp = cfg["up"]
    view.CameraParallelScale = cfg["parallel_scale"]
    Render(view)
    SaveScreenshot(fr["png"], view, ImageResolution=cfg["size"])
    Hide(src, view)
    Delete(src)
print("pvbatch: rendered", len(cfg["frames"]))
'''


class _Xvfb:
    """A private virtual X server (Xvfb -displayfd picks a free display); stopped on exit. None if it fails.
    -noreset: without it the server resets when pvbatch's probe connection closes, and pvbatch's next
    connection fails about one time in three. Its own session, so the whole group (it forks xkbcomp) is
    stopped with it."""

    def __enter__(self):
        self.proc, self.display = None, None
        r, w = os.pipe()
        try:
            cmd = ["Xvfb", "-displayfd", str(w), "-screen", "0", "1920x1200x24", "-nolisten", "tcp", "-noreset"]
            self.proc = subprocess.Popen(cmd, pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                         start_new_session=True)
        except OSError:
            os.close(r)
            os.close(w)
            return None
        os.close(w)
        buf, t0 = b"", time.monotonic()
        while b"\n" not in buf and time.monotonic() - t0 < 20 and self.proc.poll() is None:
            if select.select([r], [], [], 0.5)[0]:
                chunk = os.read(r, 64)
                if not chunk:
                    break
                buf += chunk
        os.close(r)
        if b"\n" in buf:
            self.display = ":" + buf.decode().strip()
        return self.display

    def __exit__(self, *exc):
        if self.proc is None:
            return False
        for sig in (signal.SIGTERM, signal.SIGKILL):
            try:
                os.killpg(self.proc.pid, sig)  # the group this Xvfb leads, nothing else
            except ProcessLookupError:
                break
            try:
                self.proc.wait(timeout=10)
                break
            except subprocess.TimeoutExpired:
                continue
        return False


def _pvbatch_attempts():
    """(name, command, start our own Xvfb?) in the order tried."""
    pv = shutil.which("pvbatch")
    if not pv:
        return []
    tries = []
    if os.environ.get("DISPLAY"):
        tries.append(("pvbatch", [pv], False))
    if shutil.which("Xvfb"):
        tries.append(("pvbatch on Xvfb", [pv], True))
    if shutil.which("xvfb-run") and shutil.which("xauth"):
        tries.append(("pvbatch under xvfb-run", ["xvfb-run", "-a", "-s", "-screen 0 1920x1200x24 -noreset", pv], False))
    tries.append(("pvbatch offscreen", [pv, "--force-offscreen-rendering"], False))  # EGL / OSMesa builds
    return tries


def _render_pvbatch(frames, cfg, tmp):
    """Renders each frame (points, values) to a PNG with ParaView; returns (backend, [images]) or None."""
    cfg = dict(cfg)
    cfg["frames"] = []
    for k, (pts, val) in enumerate(frames):
        vtk = tmp / f"frame{k}.vtk"
        _write_legacy_vtk(vtk, pts, val)
        cfg["frames"].append({"vtk": str(vtk), "png": str(tmp / f"frame{k}.png")})
    (tmp / "cfg.json").write_text(json.dumps(cfg))
    (tmp / "render.py").write_text(PVBATCH_SCRIPT)
    for name, cmd, own_x in _pvbatch_attempts():
        for f in cfg["frames"]:
            Path(f["png"]).unlink(missing_ok=True)
        with _Xvfb() if own_x else contextlib.nullcontext(os.environ.get("DISPLAY")) as display:
            if own_x and display is None:
                print(f"fracture.py: {name}: Xvfb did not start", file=sys.stderr)
                continue
            env = dict(os.environ, DISPLAY=display) if own_x else None
            try:
                r = subprocess.run(cmd + [str(tmp / "render.py"), str(tmp / "cfg.json")], capture_output=True,
                                   text=True, timeout=600, cwd=tmp, env=env)
            except (OSError, subprocess.TimeoutExpired) as e:
                print(f"fracture.py: {name} failed ({e})", file=sys.stderr)
                continue
        if r.returncode == 0 and all(Path(f["png"]).exists() for f in cfg["frames"]):
            return name, [plt.imread(f["png"]) for f in cfg["frames"]]
        tail = [ln for ln in (r.stderr or r.stdout).splitlines() if "ERR" in ln or "rror" in ln][:1] or [""]
        print(f"fracture.py: {name} failed (exit {r.returncode}) {tail[0][:200]}", file=sys.stderr)
    return None


def tube_3d_picture(out, info=None, backend="auto"):
    info = info or run_info(out)
    series = read_pvd(out / "particles.pvd")
    if not series:
        return None
    cm, labels = None, None
    if (out / "crack_map.csv").exists():
        cm = read_crack_map(out)
        labels = clusters(cm["z"], rel_deg(cm["theta"], info["th0_deg"]), info["rm"], 2.0 * info["spacing"])
    if cm is not None and len(cm["z"]):
        zlo, zhi = zoom_window(info, cm, labels)
        t_break = float(cm["t"].min())
    else:
        zlo, zhi = zoom_window(info, {"z": np.zeros(0)}, np.zeros(0, int))
        t_break = None
    picks = _pick_snapshots(series, t_break)
    toward, up, right = _view_frame(info["th0_deg"])
    frames, times, attached = [], [], []
    for t, f in picks:
        snap = read_vtu(f)
        p = snap["points"].astype(np.float64)
        X = p - snap["fields"]["displacement"] if "displacement" in snap["fields"] else p
        sel = (X[:, 2] >= zlo) & (X[:, 2] <= zhi)
        es = _effective_stress(snap)
        if es is None:
            raise ValueError(f"{f}: neither effective_stress nor stress among the point fields")
        frames.append((p[sel], 1e-6 * es[sel]))
        times.append(t if snap["time"] is None else snap["time"])
        # The window is fitted to the wall still attached (damage < 1, not eroded): a few cut-loose fragments
        # flung a metre off the axis would otherwise shrink the tube to a strip (late Chao runs). They are
        # still drawn where they fall inside the window.
        keep = np.ones(len(p), bool)
        if "damage" in snap["fields"]:
            keep &= np.ravel(snap["fields"]["damage"]) < 1.0
        if "eroded" in snap["fields"]:
            keep &= np.ravel(snap["fields"]["eroded"]) == 0
        attached.append(p[sel & keep] if (sel & keep).any() else p[sel])
    vmax = max(float(np.percentile(v, 99.5)) for _, v in frames if len(v)) if any(len(v) for _, v in frames) else 1.0
    vmin = 0.0
    allp = np.vstack(attached)
    hx, vy = allp @ right, allp @ up
    pad = 0.04 * (hx.max() - hx.min())
    h0, h1, v0, v1 = hx.min() - pad, hx.max() + pad, vy.min() - pad, vy.max() + pad
    width = 1400
    height = int(np.clip(width * (v1 - v0) / (h1 - h0), 300, 1400))
    # keep the world window's aspect equal to the image's
    if (v1 - v0) / (h1 - h0) < height / width:
        c, half = 0.5 * (v0 + v1), 0.5 * (h1 - h0) * height / width
        v0, v1 = c - half, c + half
    else:
        c, half = 0.5 * (h0 + h1), 0.5 * (v1 - v0) * width / height
        h0, h1 = c - half, c + half
    focal = right * 0.5 * (h0 + h1) + up * 0.5 * (v0 + v1)
    radius = 0.75 * info["spacing"]  # spheres that overlap into a closed wall
    cfg = {"size": [width, height], "vmin": vmin, "vmax": vmax, "radius": radius, "preset": PV_PRESET,
           "point_px": max(2.0, 2 * radius * width / (h1 - h0)),
           "focal": focal.tolist(), "position": (focal + 1.0 * toward).tolist(), "up": up.tolist(),
           "parallel_scale": 0.5 * (v1 - v0)}
    rendered = None
    if backend in ("auto", "pvbatch"):
        with tempfile.TemporaryDirectory(prefix="detfrac_pv_") as tmp:
            rendered = _render_pvbatch(frames, cfg, Path(tmp))
        if rendered is None and backend == "pvbatch":
            raise RuntimeError("pvbatch could not render")
    ncol = 1 if len(frames) == 1 else 2
    nrow = int(math.ceil(len(frames) / ncol))
    panel_w = 7.0
    panel_h = panel_w * (v1 - v0) / (h1 - h0)
    fig = plt.figure(figsize=(ncol * panel_w + 1.2, nrow * (panel_h + 0.6) + 1.0))
    gs = fig.add_gridspec(nrow, ncol + 1, width_ratios=[1] * ncol + [0.04], wspace=0.05, hspace=0.15)
    norm = matplotlib.colors.Normalize(vmin, vmax)
    ext_mm = [1e3 * h0, 1e3 * h1, 1e3 * v0, 1e3 * v1]
    if rendered is not None:
        how, images = rendered
    else:
        how = "matplotlib (pvbatch unavailable)" if backend == "auto" else "matplotlib"
    rng = np.random.default_rng(0)
    dots_per_mm = 72.0 * panel_w / (ext_mm[1] - ext_mm[0])
    for k, ((p, v), t) in enumerate(zip(frames, times)):
        ax = fig.add_subplot(gs[k // ncol, k % ncol])
        if rendered is not None:
            ax.imshow(images[k], extent=ext_mm, interpolation="antialiased")
        else:
            # the same orthographic view drawn with the painter's algorithm: far particles first, each a disc
            # of the rendered spheres' size, so the near wall hides the far one (mplot3d's scatter would not)
            if len(p) > MAX_POINTS_MPL:
                keep = rng.choice(len(p), MAX_POINTS_MPL, replace=False)
                p, v = p[keep], v[keep]
            order = np.argsort(p @ toward)
            q = p[order]
            ax.scatter(1e3 * (q @ right), 1e3 * (q @ up), c=v[order], cmap=CMAP, norm=norm, lw=0.15,
                       edgecolors=(0, 0, 0, 0.35), s=(2e3 * cfg["radius"] * dots_per_mm) ** 2, rasterized=True)
            ax.set_xlim(ext_mm[0], ext_mm[1])
            ax.set_ylim(ext_mm[2], ext_mm[3])
            ax.set_aspect("equal")
        ax.set_title(f"t = {1e6 * t:.0f} µs")
        if k // ncol == nrow - 1:
            ax.set_xlabel("z (mm)")
        else:
            ax.set_xticklabels([])
        if k % ncol == 0:
            ax.set_ylabel("from the tube axis (mm)")
        else:
            ax.set_yticklabels([])
        for side in ("right", "top"):
            ax.spines[side].set_visible(False)
    cax = fig.add_subplot(gs[:, ncol])
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=CMAP), cax=cax,
                 label="effective stress (MPa)", extend="max")
    fig.suptitle(f"{info['case']}: deformed tube around the notch (true scale), coloured by effective stress\n"
                 f"seen from {VIEW_AZIMUTH_DEG:.0f}° round the axis from the notch line; rendered with {how}",
                 fontsize=13)
    fig.savefig(out / "tube_3d.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out / "tube_3d.png"


# -------------------------------------------------------------------------------------------- driver
def make_all(out, backend="auto"):
    """Every fracture picture whose inputs exist; a failing picture is reported, never fatal."""
    out = Path(out)
    made = []
    try:
        info = run_info(out)
    except Exception as e:  # noqa: BLE001 — report pictures must never stop the report
        print(f"warning: fracture pictures skipped: {e}", file=sys.stderr)
        return made
    jobs = []
    if (out / "crack_map.csv").exists():
        jobs += [("crack_map.png", lambda: crack_map_picture(out, info)),
                 ("crack_growth.png", lambda: crack_growth_picture(out, info))]
    if (out / "particles.pvd").exists():
        jobs.append(("tube_3d.png", lambda: tube_3d_picture(out, info, backend)))
    for name, job in jobs:
        try:
            m = job()
            if m is not None:
                made.append(m)
        except Exception as e:  # noqa: BLE001
            print(f"warning: {name} not made: {type(e).__name__}: {e}", file=sys.stderr)
    return made


def main():
    args = sys.argv[1:]
    backend = "auto"
    if "--backend" in args:
        i = args.index("--backend")
        backend = args[i + 1]
        del args[i:i + 2]
    if len(args) != 1 or backend not in ("auto", "pvbatch", "matplotlib"):
        sys.exit("usage: fracture.py OUT_DIR [--backend auto|pvbatch|matplotlib]")
    for m in make_all(Path(args[0]), backend):
        print(f"picture: {m}")


if __name__ == "__main__":
    main()
