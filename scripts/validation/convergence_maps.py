#!/usr/bin/python3
"""convergence_maps.py — the crack maps of several Chao runs side by side (docs/validation.md: the convergence
study, one case at several resolutions; the threshold study, the three notches at several threshold factors):
the broken links of crack_map.csv separated by T_S, unrolled (angle from the notch line against z, reference
configuration), coloured by the time they broke, zoomed on the notch and one notch length either side of it
(wider if a crack runs farther).

    /usr/bin/python3 scripts/validation/convergence_maps.py OUT_DIR [OUT_DIR ...] --out PNG [--until T_S]
                     [--columns N]

Each panel is titled with its case, particle count, threshold factor, G_c (and the end condition and step
reduction, unless the shipped ones) and the crack numbers of chao_metrics.py at T_S (axial length past each notch
end, circumferential extent; up / down), so the picture and the table read the same. With --columns the panels
fill a grid row by row (N per row); panels of the same notch length share their z axis, and all share one colour
scale.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import fracture  # noqa: E402
from chao_metrics import metrics  # noqa: E402


def variant_label(resolved):
    """The second line of a panel's title: the fill pressure unless 180 kPa, the cohesive law's G_c, the venting
    unless none, the flap release distance unless off, the end condition unless clamped, and the mass scaling's
    step reduction unless 1 (runs that differ only there would have the same title otherwise)."""
    parts = []
    # The fill pressure of whichever load the run used (the gas run's, or the CJ-Taylor formula's), unless the
    # shipped 180 kPa: the load amplitude study runs the same set at 120-150 kPa.
    section = "gas" if fracture.deck_value(resolved, "load", "source") == "gas" else "load"
    p0 = fracture.deck_value(resolved, section, "initial_pressure")
    if isinstance(p0, float) and abs(p0 - 180e3) > 1.0:
        parts.append(f"P0 {p0 / 1e3:g} kPa")
    g_c = fracture.deck_value(resolved, "fracture", "energy")
    if isinstance(g_c, float) and g_c > 0:
        parts.append(f"G_c {g_c / 1e3:g} kJ/m²")
    venting = fracture.deck_value(resolved, "load", "venting")
    if venting == "coupled":
        c_d = fracture.deck_value(resolved, "load", "discharge_coefficient")
        parts.append(f"vented, C_d {c_d:g}" if isinstance(c_d, float) else "vented")
    elif venting not in (None, "none"):
        parts.append(f"{venting} venting")
    release = fracture.deck_value(resolved, "load", "flap_release_distance")
    if isinstance(release, float) and release > 0:
        parts.append(f"flaps let go at {1e3 * release:g} mm")
    ends = fracture.deck_value(resolved, "tube", "ends")
    if ends == "spring":
        stiffness = fracture.deck_value(resolved, "tube", "end_rotational_stiffness")
        parts.append(f"spring ends, {stiffness / 1e3:g} kN m/rad")
    elif ends not in (None, "clamped"):
        parts.append(f"{ends} ends")
    reduction = fracture.deck_value(resolved, "time", "max_step_reduction")
    if isinstance(reduction, float) and reduction != 1.0:
        parts.append(f"step shortened up to {reduction:g}x" if reduction < 1e8 else "no mass scaling")
    # Wrapped at about 48 characters so that neighbouring panels' titles do not run into each other.
    lines = [""]
    for part in parts:
        if lines[-1] and len(lines[-1]) + len(part) + 2 > 48:
            lines[-1] += ","
            lines.append(part)
        else:
            lines[-1] += (", " if lines[-1] else "") + part
    return "\n" + "\n".join(lines) if parts else ""


def main(argv):
    if "--out" not in argv:
        print(__doc__)
        return 2
    png = Path(argv[argv.index("--out") + 1])
    until = float(argv[argv.index("--until") + 1]) if "--until" in argv else None
    columns = int(argv[argv.index("--columns") + 1]) if "--columns" in argv else None
    values = {str(png)} | {argv[argv.index(o) + 1] for o in ("--until", "--columns") if o in argv}
    outs = [Path(a) for a in argv if not a.startswith("--") and a not in values]
    if not outs:
        print(__doc__)
        return 2
    runs = []
    for o in outs:
        info = fracture.run_info(o)
        cm = fracture.read_crack_map(o)
        t_end = until if until is not None else float(cm["t"].max()) if len(cm["t"]) else 0.0
        keep = cm["t"] <= t_end
        runs.append((o, info, {k: v[keep] for k, v in cm.items()}, metrics(o, until)))
    # Per notch length: the notch and one notch length either side, widened to those runs' broken links.
    zlim = {}
    for ln in {info["ln"] for _, info, _, _ in runs}:
        same = [(info, cm) for _, info, cm, _ in runs if info["ln"] == ln]
        zc = same[0][0]["zc"]
        z_all = np.concatenate([cm["z"] for _, cm in same] + [np.array([zc])])
        zlim[ln] = (min(zc - 1.5 * ln, float(z_all.min())) - 0.01, max(zc + 1.5 * ln, float(z_all.max())) + 0.01)
    t_all = np.concatenate([cm["t"] for _, _, cm, _ in runs if len(cm["t"])] or [np.zeros(1)])
    vmin, vmax = 1e6 * float(t_all.min()), 1e6 * float(t_all.max())
    if vmax <= vmin:
        vmax = vmin + 1
    ncol = columns or len(runs)
    nrow = -(-len(runs) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.8 * ncol + 1.2, 5.2 * nrow), sharey=True, squeeze=False)
    if nrow > 1:
        fig.subplots_adjust(hspace=0.38)
    for ax in axes.flat[len(runs):]:
        ax.set_visible(False)
    sc = None
    for ax, (o, info, cm, m) in zip(axes.flat, runs):
        th = fracture.rel_deg(cm["theta"], info["th0_deg"])
        if len(cm["z"]):
            sc = ax.scatter(1e3 * cm["z"], th, c=1e6 * cm["t"], s=3, cmap="viridis", vmin=vmin, vmax=vmax, lw=0,
                            rasterized=True)
        z0, z1 = info["zc"] - 0.5 * info["ln"], info["zc"] + 0.5 * info["ln"]
        ax.plot([1e3 * z0, 1e3 * z1], [0, 0], color="k", lw=3, solid_capstyle="butt")
        ax.set_xlim(1e3 * zlim[info["ln"]][0], 1e3 * zlim[info["ln"]][1])
        ax.set_ylim(-180, 180)
        ax.set_yticks(np.arange(-180, 181, 45))
        ax.grid(alpha=0.25)
        ax.set_xlabel("z (mm)")
        up, dn = m["upstream"], m["downstream"]
        sev = "/".join("severed" if m[f"severed_{s}"] else "–" for s in ("upstream", "downstream"))
        # Runs of one picture may have ended at different times; the panel says which moment it shows.
        t_panel_s = until if until is not None else m["t_end_s"]
        resolved = (o / "resolved.toml").read_text()
        k = fracture.deck_value(resolved, "fracture", "threshold_factor")
        ax.set_title(f"{m['case']}, {m['nodes']:,} particles ({1e3 * info['spacing']:.2f} mm), k = {k:g}"
                     f"{variant_label(resolved)}\n"
                     f"axial {1e3 * up['axial_length_m']:.0f} / {1e3 * dn['axial_length_m']:.0f} mm, "
                     f"{up['circumferential_extent_deg']:.0f} / {dn['circumferential_extent_deg']:.0f}°, {sev}"
                     + (f", {1e3 * t_panel_s:.2f} ms" if t_panel_s is not None else ""),
                     fontsize=10)
    for row in axes:
        row[0].set_ylabel("θ − θ_notch (deg)")
    if sc is not None:
        fig.colorbar(sc, ax=list(axes.flat), label="time the link broke (µs)", fraction=0.02, pad=0.01)
    t_lbl = f"links separated by t = {1e3 * until:.3g} ms" if until is not None else "links separated by the end"
    # A panel title of three lines or more (with its variant lines) would run into the figure's title at its
    # default place: lift it by the height of the tallest title (about 0.27 in a line) over the top row.
    title_lines = max(2 + variant_label((o / "resolved.toml").read_text()).count("\n") for o, _, _, _ in runs)
    fig_h_in = fig.get_size_inches()[1]
    fig.suptitle(f"{t_lbl} (black bar: the notch; detonation left to right; "
                 "up / down: either side of the notch)", fontsize=11, y=fig.subplotpars.top + 0.27 * title_lines / fig_h_in if title_lines > 2 else 0.98)
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=110, bbox_inches="tight")
    print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
