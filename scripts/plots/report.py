#!/usr/bin/python3
"""Pictures of a detfrac run, made from its output files (DESIGN.md "report"). Needs Debian's
python3-matplotlib and python3-numpy; run as  /usr/bin/python3 scripts/plots/report.py OUT_DIR.
Writes into OUT_DIR:
  lattice_notch.png   the particles around the notch, unrolled and in the cross-section, by layer;
  probes.png          every probe against time (strains, displacements, pressure on separate axes);
  energy.png          kinetic, stored and external work, and the energy balance error;
  unrolled_stress.png effective stress on the outer layer, unrolled (z against arc length), at four times;
  venting.png         (load.venting = "coupled") the open area, the gas vented and the notch pressure against
                      the rigid-tube run's;
  gas_live.png        (load.venting = "coupled") the live gas's wall load on the z-t plane of the specimen;
and, through fracture.py (see there), when their inputs exist:
  crack_map.png       broken links unrolled (angle from the notch against z), coloured by breaking time;
  crack_growth.png    axial and circumferential extent of each crack against time, with the Rayleigh slope;
  tube_3d.png         the deformed tube around the notch coloured by effective stress, at four times
                      (ParaView's pvbatch when it can render, matplotlib otherwise).
A picture that fails is reported on stderr and skipped; the others are still made."""
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from detfrac_vtu import read_pvd, read_vtu  # noqa: E402


def deck_value(resolved, section, key):
    """Reads one SI value back from resolved.toml (the SI comment when the value has units)."""
    cur = None
    for line in resolved.splitlines():
        s = line.strip()
        if s.startswith("["):
            cur = s.strip("[]")
        elif cur == section and s.startswith(key + " ="):
            comment = s.split("# ", 1)[1] if "# " in s else ""
            if comment and not comment.startswith("default"):
                return float(comment.split()[0])  # resolved.toml gives every quantity in SI here
            v = s.split("=", 1)[1].split("#")[0].strip().strip('"')
            try:
                return float(v)
            except ValueError:
                return v
    return None


def lattice_picture(out):
    series = read_pvd(out / "particles.pvd")
    snap = read_vtu(series[0][1])
    resolved = (out / "resolved.toml").read_text()
    x, y, z = snap["points"].T
    r = np.hypot(x, y)
    ri = deck_value(resolved, "tube", "inner_radius")
    h = deck_value(resolved, "tube", "wall_thickness")
    zc = deck_value(resolved, "notch", "z_center")
    ln = deck_value(resolved, "notch", "length")
    th0 = deck_value(resolved, "notch", "theta")
    enabled = deck_value(resolved, "notch", "enabled") == "true" or deck_value(resolved, "notch", "enabled") is True
    rm = ri + 0.5 * h
    th = np.angle(np.exp(1j * (np.arctan2(y, x) - (th0 or 0.0))))
    s = rm * th
    layer = snap["fields"]["layer"][:, 0] if "layer" in snap["fields"] else np.round((r - ri) / h * 3 - 0.5)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 5))
    win = 8e-3
    zlo, zhi = (zc - 0.5 * ln - win, zc - 0.5 * ln + win) if enabled else (zc - win, zc + win)
    sel = (np.abs(s) < win) & (z > zlo) & (z < zhi)
    for L in np.unique(layer[sel])[::-1]:  # outer first, so the inner layers stay visible on top
        m = sel & (layer == L)
        a1.scatter(1e3 * z[m], 1e3 * s[m], s=12 + 14 * L, label=f"layer {int(L)}", alpha=0.7)
    if enabled:
        w = deck_value(resolved, "notch", "width")
        a1.add_patch(plt.Rectangle((1e3 * (zc - 0.5 * ln), -0.5e3 * w), 1e3 * ln, 1e3 * w, fc="none", ec="k", lw=1.5))
    a1.set_xlim(1e3 * zlo, 1e3 * zhi)
    a1.set_xlabel("z (mm)")
    a1.set_ylabel("arc length from notch line at mean radius (mm)")
    a1.set_title("unrolled, around the upstream notch end")
    a1.legend(loc="upper right", fontsize=8)
    dz = np.min(np.diff(np.unique(np.round(z, 9)))) if len(z) > 1 else 1e-3
    zsec = zc
    m = (np.abs(z - zsec) < 0.51 * dz) & (np.abs(s) < 6e-3)
    a2.scatter(1e3 * s[m], 1e3 * (r[m] - ri), c=layer[m], s=40, cmap="viridis")
    a2.axhline(0, color="k", lw=0.8)
    a2.axhline(1e3 * h, color="k", lw=0.8)
    if enabled:
        d = deck_value(resolved, "notch", "depth")
        w = deck_value(resolved, "notch", "width")
        a2.add_patch(plt.Rectangle((-0.5e3 * w, 1e3 * (h - d)), 1e3 * w, 1e3 * d, fc="0.85", ec="k"))
    a2.set_xlabel("arc length (mm)")
    a2.set_ylabel("r - r_i (mm)")
    a2.set_title(f"cross-section at z = {1e3 * zsec:.1f} mm (notch shaded)")
    a2.set_ylim(-0.3, 1e3 * h + 0.3)
    summary = json.loads((out / "summary.json").read_text())
    fig.suptitle(f"{summary['case']}: {summary['nodes']} particles, {summary['links']} links")
    fig.tight_layout()
    fig.savefig(out / "lattice_notch.png", dpi=110)
    plt.close(fig)
    return out / "lattice_notch.png"


def read_csv(path):
    lines = Path(path).read_text().strip().splitlines()
    head = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]]) if len(lines) > 1 else np.zeros((0, len(head)))
    return head, data.reshape(-1, len(head))


def probes_picture(out):
    head, d = read_csv(out / "probes.csv")
    if d.shape[0] < 2 or len(head) < 2:
        return None
    summary = json.loads((out / "summary.json").read_text())
    kinds = {name: info["quantity"] for name, info in summary.get("solid", {}).get("probes", {}).items()}
    groups = {"strain": [], "displacement": [], "pressure": [], "other": []}
    for j, name in enumerate(head[1:], start=1):
        q = kinds.get(name, "")
        key = "strain" if "strain" in q else "displacement" if "displacement" in q else "pressure" if q == "pressure" else "other"
        groups[key].append(j)
    used = [k for k, v in groups.items() if v]
    fig, axes = plt.subplots(len(used), 1, figsize=(10, 3.2 * len(used)), sharex=True, squeeze=False)
    units = {"strain": ("hoop/axial strain (-)", 1.0), "displacement": ("radial displacement (um)", 1e6),
             "pressure": ("pressure (MPa)", 1e-6), "other": ("value", 1.0)}
    for ax, key in zip(axes[:, 0], used):
        for j in groups[key]:
            ax.plot(1e6 * d[:, 0], units[key][1] * d[:, j], label=head[j])
        ax.set_ylabel(units[key][0])
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (us)")
    fig.suptitle(f"{summary['case']}: probes")
    fig.tight_layout()
    fig.savefig(out / "probes.png", dpi=110)
    plt.close(fig)
    return out / "probes.png"


def energy_picture(out):
    head, d = read_csv(out / "history.csv")
    if d.shape[0] < 2:
        return None
    col = {h: j for j, h in enumerate(head)}
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for name in ("kinetic_J", "strain_energy_J", "internal_work_J", "stress_work_J", "external_work_J",
                 "damping_work_J"):
        if name in col:
            a1.plot(1e6 * d[:, 0], d[:, col[name]], label=name)
    a1.set_ylabel("energy (J)")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.semilogy(1e6 * d[:, 0], np.maximum(d[:, col["energy_error"]], 1e-16))
    a2.set_ylabel("balance error / largest energy so far")
    a2.set_xlabel("time (us)")
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "energy.png", dpi=110)
    plt.close(fig)
    return out / "energy.png"


def unrolled_stress_picture(out):
    series = read_pvd(out / "particles.pvd")
    if len(series) < 2:
        return None
    picks = [series[int(round(k * (len(series) - 1) / 3))] for k in range(4)]
    resolved = (out / "resolved.toml").read_text()
    ri = deck_value(resolved, "tube", "inner_radius")
    h = deck_value(resolved, "tube", "wall_thickness")
    th0 = deck_value(resolved, "notch", "theta") or 0.0
    rm = ri + 0.5 * h
    fig, axes = plt.subplots(1, 4, figsize=(14, 6), sharey=True)
    vmax = None
    snaps = [read_vtu(f) for _, f in picks]
    for snap in snaps:
        if "effective_stress" not in snap["fields"] and "stress" in snap["fields"]:
            sx, sy, sz, txy, tyz, txz = snap["fields"]["stress"].T  # von Mises from the symmetric tensor
            vm = np.sqrt(0.5 * ((sx - sy) ** 2 + (sy - sz) ** 2 + (sz - sx) ** 2) + 3 * (txy**2 + tyz**2 + txz**2))
            snap["fields"]["effective_stress"] = vm[:, None]
    if not any("effective_stress" in sn["fields"] for sn in snaps):
        return None
    for snap in snaps:
        if "effective_stress" in snap["fields"]:
            m = float(np.percentile(snap["fields"]["effective_stress"][:, 0], 99.9))
            vmax = m if vmax is None else max(vmax, m)
    for ax, (t, _), snap in zip(axes, picks, snaps):
        if "effective_stress" not in snap["fields"]:
            ax.set_title("no effective_stress field")
            continue
        x, y, z = snap["points"].T
        r = np.hypot(x, y)
        outer = r > ri + (2.0 / 3.0) * h
        th = np.angle(np.exp(1j * (np.arctan2(y, x) - th0)))
        sc = ax.scatter(1e3 * rm * th[outer], 1e3 * z[outer], c=1e-6 * snap["fields"]["effective_stress"][outer, 0], s=2,
                        cmap="inferno", vmin=0, vmax=1e-6 * (vmax or 1))
        ax.set_title(f"t = {1e6 * t:.0f} us")
        ax.set_xlabel("arc length from notch line (mm)")
    axes[0].set_ylabel("z (mm)")
    fig.colorbar(sc, ax=axes, label="effective stress, outer layer (MPa)", shrink=0.8)
    fig.savefig(out / "unrolled_stress.png", dpi=100)
    plt.close(fig)
    return out / "unrolled_stress.png"


def venting_picture(out):
    """load.venting = "coupled": the wall's open area and the gas vented against time, and the notch
    pressure of the coupled load beside the rigid-tube run's (gas_pressure.csv at the same z)."""
    if not (out / "gas_vent.csv").exists():
        return None
    head, d = read_csv(out / "gas_vent.csv")
    if d.shape[0] < 2:
        return None
    summary = json.loads((out / "summary.json").read_text())
    col = {h: j for j, h in enumerate(head)}
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    t_us = 1e6 * d[:, 0]
    axes[0].plot(t_us, 1e4 * d[:, col["open_area_m2"]])
    axes[0].set_ylabel("open area of the wall (cm^2)")
    axes[1].plot(t_us, 1e3 * d[:, col["vented_mass_kg"]])
    axes[1].set_ylabel("gas vented (g)")
    probes = summary.get("solid", {}).get("probes", {})
    pressure = [name for name, info in probes.items() if info["quantity"] == "pressure"]
    if pressure and (out / "probes.csv").exists() and (out / "gas_pressure.csv").exists():
        ph, pd = read_csv(out / "probes.csv")
        name = pressure[0]
        z = probes[name]["z_m"]
        rows = (out / "gas_pressure.csv").read_text().strip().splitlines()
        ts = np.array([float(v) for v in rows[0].split(",")[1:]])
        table = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
        k = int(np.argmin(np.abs(table[:, 0] - z)))
        axes[2].plot(1e6 * pd[:, 0], 1e-6 * pd[:, ph.index(name)], label=f"{name}, coupled (vented)")
        axes[2].plot(1e6 * ts, 1e-6 * table[k, 1:], "--", label=f"rigid-tube run at z = {1e3 * table[k, 0]:.0f} mm")
        axes[2].legend(fontsize=8)
    axes[2].set_ylabel("overpressure (MPa)")
    axes[2].set_xlabel("time (us)")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"{summary['case']}: venting through the cracks (C_d = {summary['venting']['discharge_coefficient']})")
    fig.tight_layout()
    fig.savefig(out / "venting.png", dpi=110)
    plt.close(fig)
    return out / "venting.png"


def live_gas_picture(out):
    """load.venting = "coupled": the live gas's wall load p - p0 on the z-t plane of the specimen
    (gas_live_pressure.csv), with the notch marked; the rigid run's gas_xt.png cannot show venting."""
    path = out / "gas_live_pressure.csv"
    if not path.exists():
        return None
    with open(path) as f:
        z = np.array([float(v) for v in f.readline().strip().split(",")[1:]])
    d = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if d.shape[0] < 2:
        return None
    summary = json.loads((out / "summary.json").read_text())
    resolved = (out / "resolved.toml").read_text() if (out / "resolved.toml").exists() else ""
    fig, ax = plt.subplots(figsize=(8, 5))
    m = ax.pcolormesh(1e3 * z, 1e3 * d[:, 0], 1e-6 * d[:, 1:], shading="auto", cmap="inferno")
    fig.colorbar(m, ax=ax, label="wall load p - p0 (MPa)")
    zc, ln = deck_value(resolved, "notch", "z_center"), deck_value(resolved, "notch", "length")
    if isinstance(zc, float) and isinstance(ln, float):
        for zz in (zc - 0.5 * ln, zc + 0.5 * ln):
            ax.axvline(1e3 * zz, color="c", lw=0.8, ls="--")
        ax.text(1e3 * zc, 1e3 * d[-1, 0], "notch", color="c", ha="center", va="top", fontsize=8)
    ax.set_xlabel("z along the specimen (mm)")
    ax.set_ylabel("time (ms)")
    ax.set_title(f"{summary['case']}: the live gas with venting (C_d = {summary['venting']['discharge_coefficient']})",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "gas_live.png", dpi=120)
    plt.close(fig)
    return out / "gas_live.png"


def main():
    out = Path(sys.argv[1])
    made = []
    for picture in (lattice_picture, probes_picture, energy_picture, unrolled_stress_picture, venting_picture,
                    live_gas_picture):
        try:
            made.append(picture(out))
        except Exception as e:  # noqa: BLE001 — one broken picture must not cost the others
            print(f"warning: {picture.__name__} failed: {type(e).__name__}: {e}", file=sys.stderr)
    if (out / "crack_map.csv").exists() or (out / "particles.pvd").exists():
        try:
            import fracture

            made += fracture.make_all(out)  # crack_map.png, crack_growth.png, tube_3d.png; never raises
        except Exception as e:  # noqa: BLE001
            print(f"warning: fracture pictures failed: {type(e).__name__}: {e}", file=sys.stderr)
    for m in made:
        if m is not None:
            print(f"picture: {m}")


if __name__ == "__main__":
    main()
