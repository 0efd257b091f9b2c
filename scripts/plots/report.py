#!/usr/bin/python3
"""Pictures of a detfrac run, made from its output files (DESIGN.md "report"). Needs Debian's
python3-matplotlib and python3-numpy; run as  /usr/bin/python3 scripts/plots/report.py OUT_DIR.
Writes OUT_DIR/lattice_notch.png: the particles around the notch, unrolled (arc length against z)
and in the cross-section through the notch centre, coloured by layer."""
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
            if "# " in s and not s.split("# ")[1].startswith("default"):
                return float(s.split("# ")[1].split()[0])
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


def main():
    out = Path(sys.argv[1])
    made = [lattice_picture(out)]
    for m in made:
        print(f"picture: {m}")


if __name__ == "__main__":
    main()
