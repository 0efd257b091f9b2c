#!/usr/bin/python3
"""Write a LAMMPS (atom_style peri) data file of detfrac's thin benchmark tube.

Throughput comparison only (LAMMPS PMB vs detfrac): same cell-centred lattice as
detfrac -- 3 layers through the wall at r_i + (k+0.5)*h/3, n_theta = round(2*pi*Rm/s)
columns, n_z = round(L/s) rings, s = sqrt(2*pi*Rm*L*3/N).  Al, E = 69 GPa, rho = 2719.
PMB has nu = 1/4 fixed, so K = E/(3*(1-2*nu)); micromodulus c = 18K/(pi*delta^4).
Horizon delta = M*s (M = 2.9 gives 74 bonds for interior particles).
Each particle gets a 1 m/s outward radial velocity (the "kick").

Usage: gen_tube.py N [M] -> writes tube_N.data and tube_N.vars (LAMMPS variables
lc, delta, cmicro, dt) in the current directory; prints lattice and bond stats.
"""
import sys
import numpy as np
from scipy.spatial import cKDTree

N = int(sys.argv[1]); M = float(sys.argv[2]) if len(sys.argv) > 2 else 2.9
ri, h, L, Rm = 19.75e-3, 0.89e-3, 914e-3, 20.195e-3          # m
E, rho, v0 = 69e9, 2719.0, 1.0
s = np.sqrt(2 * np.pi * Rm * L * 3 / N)
nt, nz = round(2 * np.pi * Rm / s), round(L / s)
dr, dth, dz = h / 3, 2 * np.pi / nt, L / nz
R, T, Z = np.meshgrid(ri + (np.arange(3) + 0.5) * dr, np.arange(nt) * dth,
                      (np.arange(nz) + 0.5) * dz, indexing="ij")
R, T, Z = R.ravel(), T.ravel(), Z.ravel()
X, Y = R * np.cos(T), R * np.sin(T)
V = R * dr * dth * dz                                            # cell volume
n = len(R)
delta = M * s
cmicro = 18 * (E / 1.5) / (np.pi * delta**4)

# bond count and Silling-Askari stable step: dt < sqrt(2 rho / sum_j V_j c/|xi|)
P = np.c_[X, Y, Z]
pairs = cKDTree(P).query_pairs(delta, output_type="ndarray")
nb = np.bincount(pairs.ravel(), minlength=n)
xi = np.linalg.norm(P[pairs[:, 0]] - P[pairs[:, 1]], axis=1)
k = np.zeros(n)
np.add.at(k, pairs[:, 0], V[pairs[:, 1]] * cmicro / xi)
np.add.at(k, pairs[:, 1], V[pairs[:, 0]] * cmicro / xi)
dtc = np.sqrt(2 * rho / k.max()); dt = 0.5 * dtc

tag = f"tube_{N}"
with open(tag + ".data", "w") as f:
    f.write(f"detfrac thin tube N={n} s={s:.6g} (gen_tube.py)\n\n{n} atoms\n1 atom types\n\n")
    b = ri + h + 1e-3
    f.write(f"{-b} {b} xlo xhi\n{-b} {b} ylo yhi\n{-1e-3} {L + 1e-3} zlo zhi\n\nAtoms # peri\n\n")
    np.savetxt(f, np.c_[np.arange(1, n + 1), np.ones(n), V, np.full(n, rho), X, Y, Z],
               fmt="%d %d %.10e %.6g %.10e %.10e %.10e")
    f.write("\nVelocities\n\n")
    np.savetxt(f, np.c_[np.arange(1, n + 1), v0 * np.cos(T), v0 * np.sin(T), np.zeros(n)],
               fmt="%d %.8e %.8e %.1f")
with open(tag + ".vars", "w") as f:
    f.write(f"variable lc equal {s:.10e}\nvariable delta equal {delta:.10e}\n"
            f"variable cmicro equal {cmicro:.10e}\nvariable dt equal {dt:.4e}\n")
print(f"{tag}: n={n} s={s*1e3:.4f} mm n_theta={nt} n_z={nz} delta={delta*1e3:.4f} mm "
      f"bonds/particle mean={nb.mean():.2f} min={nb.min()} max={nb.max()} "
      f"c={cmicro:.4e} dt_crit={dtc:.3e} dt={dt:.3e}")
