#!/usr/bin/python3
"""scripts/validation/gas_state.py against a checkpoint whose gas is known exactly: a driver of 0.3 m and a
specimen of 0.2 m in 1 mm cells, each cell's conserved state written from a chosen (ρ, u, p, Y) by the
conserved form of src/detfrac/gas/eos.hpp (ρE = p/(γ−1) + ½ρu² + ρYq); the script must give back p, u, the
Mach number u/√(γp/ρ) and the isentropic total pressure p(1 + (γ−1)/2 M²)^(γ/(γ−1)) to rounding, place the
cells at z = x − driver (cell centres), and report the solid time t_gas − arrival_at_z0_s.
Usage: test_gas_state.py"""
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "validation"))
import gas_state  # noqa: E402


def main():
    import h5py

    gam, q = 1.1412, 9.18e6
    driver, spec = 0.3, 0.2
    n = 500
    x = (np.arange(n) + 0.5) * (driver + spec) / n
    rho = 0.5 + 0.3 * np.sin(7 * x)
    u = 1800 * np.cos(5 * x)  # sub- and supersonic, both directions
    p = 2e5 + 4e5 * x
    Y = np.where(x < 0.1, 0.2, 0.0)  # unburnt gas near the closed end: q must be taken out
    E = p / (gam - 1) + 0.5 * rho * u * u + rho * Y * q
    fails = []
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)
        (out / "summary.json").write_text(json.dumps({"gas": {
            "gamma": gam, "heat_release_J_kg": q, "tube_length_m": driver + spec, "initial_pressure_Pa": 1.5e5,
            "arrival_at_z0_s": 2.5e-4}}))
        (out / "resolved.toml").write_text('[gas]\ndriver_length = "300 mm"  # 0.3 m\n')
        with h5py.File(out / "checkpoint.h5", "w") as f:
            f["coupled.gas.cons"] = np.column_stack([rho, rho * u, E, rho * Y])
            f["coupled.gas.scalars"] = np.array([[1.25e-3], [0.0]])
        s = gas_state.gas_state(out)
        c = np.sqrt(gam * p / rho)
        M = u / c
        pt = p * (1 + 0.5 * (gam - 1) * M * M) ** (gam / (gam - 1))
        for name, got, want in (("p", s["p_Pa"], p), ("u", s["u_m_s"], u), ("Mach", s["mach"], M),
                                ("total pressure", s["p_total_Pa"], pt), ("z", s["z_m"] + driver, x)):
            err = np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-300 if name != "z" else 1.0))
            ok = err <= 1e-9
            print(f"{'ok  ' if ok else 'FAIL'} {name}: largest relative error {err:.2e} (limit 1e-9)")
            if not ok:
                fails.append(name)
        ok = abs(s["t_s"] - 1.0e-3) <= 1e-15
        print(f"{'ok  ' if ok else 'FAIL'} solid time {s['t_s']:.6g} s (expected 1e-3)")
        if not ok:
            fails.append("time")
        sup = int((np.abs(M) > 1).sum())
        print(f"     ({sup} of {n} cells supersonic, {int((Y > 0).sum())} with unburnt gas)")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
