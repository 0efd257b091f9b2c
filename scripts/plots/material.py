#!/usr/bin/python3
"""Stress-strain and temperature of a `detfrac material` run: OUT_DIR/material.csv -> OUT_DIR/material.png."""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = Path(sys.argv[1])
d = np.loadtxt(out / "material.csv", delimiter=",", skiprows=1)
fig, ax = plt.subplots(figsize=(7, 4.5))
ax.plot(d[:, 1], 1e-6 * d[:, 2], label="stress")
ax.set_xlabel("strain (logarithmic; shear: gamma)")
ax.set_ylabel("stress (MPa)")
ax.grid(alpha=0.3)
ax2 = ax.twinx()
ax2.plot(d[:, 1], d[:, 4], color="C3", ls="--", label="temperature")
ax2.set_ylabel("temperature (K)", color="C3")
fig.tight_layout()
fig.savefig(out / "material.png", dpi=110)
