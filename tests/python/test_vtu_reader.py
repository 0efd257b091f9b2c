#!/usr/bin/python3
"""Reads detfrac's VTU output back with an independent reader (scripts/plots/detfrac_vtu.py: XML parser
+ numpy, no VTK, no detfrac code): runs a small case and
checks point count, field names and shapes, and that the nodal volumes sum to the exact wall volume
minus the notch (pi (ro^2 - ri^2) L - alpha (ro^2 - (ro - d)^2) L_n, alpha = w / (2 ro)).
Usage: test_vtu_reader.py <detfrac binary> <source dir>"""
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts" / "plots"))
from detfrac_vtu import read_pvd, read_vtu  # noqa: E402

def main():
    binary, src = sys.argv[1], Path(sys.argv[2])
    ri, h, L, Ln, d, w = 19.75e-3, 0.89e-3, 0.08, 25.4e-3, 0.6e-3, 0.3e-3
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "o"
        sets = [f'tube.length={L}', 'notch.z_center=0.04', f'notch.length={Ln}', 'particles.spacing="1.5 mm"',
                'output.fields=["displacement", "stress", "volume", "layer"]', 'probe=[]', 'time.end="1 us"', 'output.interval="1 ms"']
        cmd = [binary, "run", str(src / "cases/chao_1in.toml"), "--out", str(out)]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True)
        summary = json.loads((out / "summary.json").read_text())
        series = read_pvd(out / "particles.pvd")
        assert series[0][1].name == "particles_00000.vtu", series
        v = read_vtu(series[0][1])

    n = v["n"]
    assert n == summary["nodes"], (n, summary["nodes"])
    assert v["points"].shape == (n, 3)
    assert set(v["fields"]) == {"displacement", "stress", "volume", "layer"}, v["fields"].keys()
    assert v["fields"]["displacement"].shape == (n, 3)
    assert v["fields"]["stress"].shape == (n, 6)
    assert np.array_equal(v["cells"]["connectivity"].ravel(), np.arange(n))
    assert np.array_equal(v["cells"]["offsets"].ravel(), np.arange(1, n + 1))
    assert np.all(v["cells"]["types"] == 1)
    r = np.hypot(v["points"][:, 0], v["points"][:, 1])
    assert r.min() > ri and r.max() < ri + h
    ro = ri + h
    exact = math.pi * (ro**2 - ri**2) * L - w / (2 * ro) * (ro**2 - (ro - d) ** 2) * Ln
    vol = v["fields"]["volume"].sum()
    # volumes are stored as Float32 (7 digits): the sum is exact to float precision
    assert abs(vol / exact - 1) < 1e-6, (vol, exact)
    layers = np.unique(v["fields"]["layer"])
    assert list(layers) == [0, 1, 2], layers
    print(f"VTU read back independently: {n} points, fields {sorted(v['fields'])}, volume error {abs(vol / exact - 1):.2e}")


if __name__ == "__main__":
    main()
