#!/usr/bin/python3
"""Pictures of a detfrac gas run, made from its CSV files (docs/theory.md "Gas dynamics"). Needs Debian's
python3-matplotlib and python3-numpy; run as  /usr/bin/python3 scripts/plots/gas.py OUT_DIR.
Writes into OUT_DIR:
  gas_history.png  wall pressure at the notch station against time, with the analytic CJ-Taylor-Zel'dovich
                   curve of the model's own CJ state over it (like Fig. 1 of the paper);
  gas_xt.png       pressure on the x-t plane (the front, the Taylor fan and the plateau), with the CJ front
                   x = U t and the plateau edge x = c3 t of the analytic solution."""
import json
import sys
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the run does not fail for want of pictures
    print(f"gas pictures skipped: {e}")
    sys.exit(0)


def main(out):
    out = Path(out)
    summary = json.loads((out / "summary.json").read_text())
    g = summary["gas"]
    h = np.genfromtxt(out / "gas_history.csv", delimiter=",", names=True)
    p0 = g["initial_pressure_Pa"]

    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(1e3 * h["time_s"], 1e-6 * h["p_Pa"], lw=1.2, label=f"{g['solver']} ({g['reaction']})")
    ax.plot(1e3 * h["time_s"], 1e-6 * h["p_cj_tz_Pa"], "k--", lw=1.0, label="CJ–Taylor–Zel'dovich (model's CJ)")
    ax.axhline(1e-6 * g["tz_plateau_pressure_Pa"], color="0.6", lw=0.6, ls=":")
    t_arr = g.get("notch_arrival_s", -1)
    if t_arr > 0:  # from a little before the front reaches the station, as in the paper's Fig. 1
        span = h["time_s"][-1] - t_arr
        ax.set_xlim(1e3 * max(0.0, t_arr - max(0.15 * span, 2e-5)), 1e3 * h["time_s"][-1])
    ax.set_xlabel("time after ignition (ms)")
    ax.set_ylabel("pressure (MPa)")
    ax.set_title(
        f"Wall pressure at x = {g['notch_station_x_m']:.3f} m from the closed end\n"
        f"U = {g['front_speed_m_s']:.1f} m/s (U_CJ {g['cj_speed_m_s']:.1f}), "
        f"peak {1e-6 * g['peak_pressure_Pa']:.3f} MPa (p_CJ {1e-6 * g['cj_pressure_Pa']:.3f}), "
        f"p0 = {1e-3 * p0:.0f} kPa",
        fontsize=9,
    )
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "gas_history.png", dpi=130)
    plt.close(fig)

    with open(out / "gas_xt.csv") as f:
        x = np.array([float(v) for v in f.readline().strip().split(",")[1:]])
    d = np.loadtxt(out / "gas_xt.csv", delimiter=",", skiprows=1, ndmin=2)
    t, p = d[:, 0], d[:, 1:]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    m = ax.pcolormesh(x, 1e3 * t, 1e-6 * p, shading="auto", cmap="inferno")
    fig.colorbar(m, ax=ax, label="pressure (MPa)")
    tt = np.linspace(0, t.max(), 50)
    ax.plot(g["cj_speed_m_s"] * tt, 1e3 * tt, "c--", lw=0.8, label="x = U_CJ t")
    ax.plot(g["tz_plateau_sound_speed_m_s"] * tt, 1e3 * tt, "w:", lw=0.8, label="x = c3 t (plateau edge)")
    ax.axvline(g["notch_station_x_m"],
               color="0.8", lw=0.6, ls="-.", label="notch station")
    ax.set_xlim(0, x.max())
    ax.set_ylim(0, 1e3 * t.max())
    ax.set_xlabel("x from the closed end (m)")
    ax.set_ylabel("time (ms)")
    ax.set_title("Detonation in the rigid tube: pressure on the x–t plane", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(out / "gas_xt.png", dpi=130)
    plt.close(fig)
    print(f"wrote {out / 'gas_history.png'} and {out / 'gas_xt.png'}")


if __name__ == "__main__":
    main(sys.argv[1])
