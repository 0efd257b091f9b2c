#!/usr/bin/python3
"""gas_state.py — the live 1D gas of a coupled run (load.venting = "coupled"; src/detfrac/gas/coupled.*,
docs/theory.md "Venting through the cracks") at its checkpoint: pressure, density, velocity, Mach number and
total pressure along the tube, from the conserved state the checkpoint carries (coupled.gas.cons, finite-volume
cells over the driver and the specimen). gas_live_pressure.csv holds the wall's pressure only; whether the gas
at a crack is standing, streaming or shocked needs the velocity as well.

    /usr/bin/python3 scripts/validation/gas_state.py OUT_DIR [--z Z1,Z2,...] [--png FILE] [--json FILE]

Prints one row per station (z in m from the specimen's upstream end; by default every 50 mm along the specimen
and at the driver's middle). --png draws p - p0 and the Mach number along the specimen over the broken links
per mm of crack_map.csv up to the checkpoint's time. Needs python3-h5py. The state is a perfect gas with heat
release (src/detfrac/gas/eos.hpp): p = (γ − 1)(ρE − ½ρu² − ρYq), c² = γp/ρ, with γ and q from summary.json
(the run's fit); the total pressure is the isentropic p (1 + (γ−1)/2 M²)^(γ/(γ−1)).
"""
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "plots"))
import fracture  # noqa: E402


def gas_state(out):
    """The cell centres z (m, from the specimen's upstream end) and the state of every cell, with the
    checkpoint's solid time (s) and the fill pressure p0 (Pa)."""
    import h5py

    out = Path(out)
    g = json.loads((out / "summary.json").read_text()).get("gas") or {}
    for key in ("gamma", "heat_release_J_kg", "tube_length_m", "initial_pressure_Pa", "arrival_at_z0_s"):
        if g.get(key) is None:
            raise SystemExit(f"{out / 'summary.json'}: gas.{key} missing (not a run with the gas load?)")
    resolved = (out / "resolved.toml").read_text()
    driver = fracture.deck_value(resolved, "gas", "driver_length")
    if not isinstance(driver, float):
        raise SystemExit(f"{out / 'resolved.toml'}: gas.driver_length missing")
    with h5py.File(out / "checkpoint.h5", "r") as f:
        if "coupled.gas.cons" not in f:
            raise SystemExit(f"{out / 'checkpoint.h5'}: no coupled gas (load.venting = \"coupled\" runs only)")
        U = f["coupled.gas.cons"][:]
        t_gas = float(f["coupled.gas.scalars"][0, 0])
    gam, q = float(g["gamma"]), float(g["heat_release_J_kg"])
    rho, mom, E, rY = U.T
    u = mom / rho
    Y = np.clip(rY / rho, 0.0, 1.0)
    p = (gam - 1) * (E - 0.5 * rho * u * u - rho * Y * q)
    c = np.sqrt(gam * p / rho)
    M = u / c
    dx = float(g["tube_length_m"]) / len(U)
    z = (np.arange(len(U)) + 0.5) * dx - driver
    p_total = p * (1 + 0.5 * (gam - 1) * M * M) ** (gam / (gam - 1))
    return {"z_m": z, "p_Pa": p, "rho_kg_m3": rho, "u_m_s": u, "mach": M, "p_total_Pa": p_total, "Y": Y,
            "t_s": t_gas - float(g["arrival_at_z0_s"]), "p0_Pa": float(g["initial_pressure_Pa"]), "driver_m": driver}


def main(argv):
    args = list(argv)
    opt = {}
    for flag in ("--z", "--png", "--json"):
        if flag in args:
            k = args.index(flag)
            if k + 1 >= len(args):
                raise SystemExit(f"gas_state.py: {flag} needs a value")
            opt[flag] = args[k + 1]
            del args[k:k + 2]
    if len(args) != 1:
        raise SystemExit(__doc__)
    out = Path(args[0])
    s = gas_state(out)
    info = fracture.run_info(out)
    if "--z" in opt:
        stations = [float(v) for v in opt["--z"].split(",")]
    else:
        stations = [-0.5 * s["driver_m"]] + list(np.arange(0.0, info["L"] + 1e-9, 0.05))
    print(f"{out}: gas at t = {1e3 * s['t_s']:.4g} ms (solid time), fill {s['p0_Pa'] / 1e3:.4g} kPa")
    print("   z (mm)   p - p0 (MPa)   rho (kg/m3)   u (m/s)    Mach   p_total - p0 (MPa)")
    rows = []
    for zz in stations:
        k = int(np.argmin(np.abs(s["z_m"] - zz)))
        r = {key: float(s[key][k]) for key in ("z_m", "p_Pa", "rho_kg_m3", "u_m_s", "mach", "p_total_Pa")}
        rows.append(r)
        print(f"{1e3 * r['z_m']:9.1f}   {(r['p_Pa'] - s['p0_Pa']) / 1e6:12.3f}   {r['rho_kg_m3']:11.3f}   "
              f"{r['u_m_s']:7.0f}   {r['mach']:5.2f}   {(r['p_total_Pa'] - s['p0_Pa']) / 1e6:18.3f}")
    if "--json" in opt:
        Path(opt["--json"]).write_text(json.dumps({"t_s": s["t_s"], "p0_Pa": s["p0_Pa"], "stations": rows}, indent=1))
    if "--png" in opt:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        on = (s["z_m"] >= 0) & (s["z_m"] <= info["L"])
        fig, ax = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True)
        zmm = 1e3 * s["z_m"][on]
        ax[0].plot(zmm, (s["p_Pa"][on] - s["p0_Pa"]) / 1e6, label="p - p0")
        ax[0].plot(zmm, (s["p_total_Pa"][on] - s["p0_Pa"]) / 1e6, "--", label="total pressure - p0")
        ax[0].set_ylabel("MPa")
        ax[0].legend(loc="upper right")
        ax[1].plot(zmm, s["mach"][on])
        ax[1].axhline(1, color="0.6", lw=0.8)
        ax[1].axhline(-1, color="0.6", lw=0.8)
        ax[1].set_ylabel("Mach number u/c")
        if (out / "crack_map.csv").exists():
            cm = fracture.read_crack_map(out)
            zc = 1e3 * cm["z"][cm["t"] <= s["t_s"]]
            ax[2].hist(zc, bins=np.arange(0, 1e3 * info["L"] + 1, 1.0), color="C3")
        ax[2].set_ylabel("separated links per mm")
        ax[2].set_xlabel("z along the specimen (mm)")
        zn0, zn1 = 1e3 * (info["zc"] - 0.5 * info["ln"]), 1e3 * (info["zc"] + 0.5 * info["ln"])
        for a in ax:
            a.axvspan(zn0, zn1, color="0.9", zorder=0)
        ax[0].set_title(f"{out.name}: the live gas at {1e3 * s['t_s']:.3g} ms (notch shaded)")
        fig.tight_layout()
        fig.savefig(opt["--png"], dpi=110)
        print(f"wrote {opt['--png']}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
