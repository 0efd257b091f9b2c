#!/usr/bin/env bash
# convergence.sh — refinement study of the elastic EFG tube against closed forms:
#   static hoop strain at mid-wall under 3.378 MPa, open (free) ends  -> Lamé, computed here
#     (60 mm tube, gauge at mid-length: far enough from the free ends that their disturbance has decayed);
#   breathing frequency of a short free tube after a radial kick      -> sqrt(E/rho)/(2 pi R_mean).
# Refines the in-plane spacing and the number of layers together. Prints one line per level and the
# observed order p = log(e1/e2)/log(h1/h2) between successive levels.
# Usage: bench/convergence.sh [build/release/apps/detfrac]
set -euo pipefail
bin=${1:-build/release/apps/detfrac}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
levels=("3 2.0" "3 1.5" "4 1.5" "6 1.0")
py=/usr/bin/python3
printf '%-8s %-10s %-9s %-14s %-12s %-14s %-12s\n' layers spacing nodes static_err breath_err static_order breath_order
prev=""
for lv in "${levels[@]}"; do
  set -- $lv; L=$1; S=$2
  common=(--set tube.ends=free --set notch.enabled=false --set particles.layers=$L --set "particles.spacing=\"$S mm\"" --set output.interval=1)
  "$bin" run cases/chao_2in.toml --out "$work/s" "${common[@]}" --set 'tube.length="60 mm"' --set load.source=static \
    --set 'load.pressure="3.378 MPa"' --set 'load.ramp="40 us"' --set 'time.end="150 us"' --set 'time.damping="3e5 1/s"' \
    --set 'probe=[{name="hoop", z="30 mm", theta="10 deg"}]' >/dev/null 2>&1
  "$bin" run cases/chao_2in.toml --out "$work/b" "${common[@]}" --set 'tube.length="15 mm"' --set load.source=none \
    --set 'initial.radial_velocity="1 m/s"' --set 'time.end="200 us"' \
    --set 'probe=[{name="ur", z="7.5 mm", theta="30 deg", quantity="radial_displacement"}]' >/dev/null 2>&1
  line=$($py - "$work" "$L" "$S" "$prev" <<'PY'
import sys, json, math
import numpy as np
work, L, S, prev = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
E, nu, rho, ri, h = 69e9, 0.33, 2719.0, 19.75e-3, 0.89e-3
ro, rm, p = ri + h, ri + h / 2, 3.378e6
A = p * ri**2 / (ro**2 - ri**2); B = A * ro**2
lame = ((A + B / rm**2) - nu * (A - B / rm**2)) / E
s = np.loadtxt(f"{work}/s/probes.csv", delimiter=",", skiprows=1)
es = s[-1, 1] / lame - 1
b = np.loadtxt(f"{work}/b/probes.csv", delimiter=",", skiprows=1)
t, u = b[:, 0], b[:, 1] - b[:, 1].mean()
up = [t[k-1] + (t[k]-t[k-1]) * (-u[k-1]) / (u[k]-u[k-1]) for k in range(1, len(t)) if u[k-1] < 0 <= u[k]]
f = (len(up) - 1) / (up[-1] - up[0])
eb = f / (math.sqrt(E / rho) / (2 * math.pi * rm)) - 1
n = json.load(open(f"{work}/s/summary.json"))["nodes"]
hh = S / 1.5 * 3 / L  # refinement measure relative to (3 layers, 1.5 mm)
orders = ["-", "-"]
if prev:
    ph, pes, peb = map(float, prev.split(":"))
    orders = [f"{math.log(abs(pes) / abs(es)) / math.log(ph / hh):.2f}", f"{math.log(abs(peb) / abs(eb)) / math.log(ph / hh):.2f}"]
print(f"{L:<8d} {S:<10.2f} {n:<9d} {es:<+14.3e} {eb:<+12.3e} {orders[0]:<14} {orders[1]:<12}|{hh}:{es}:{eb}")
PY
)
  echo "${line%%|*}"
  prev=${line##*|}
done
