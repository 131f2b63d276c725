#!/usr/bin/env python3
"""Write ../shared/bench/granular20k_initial.csv as a LAMMPS data file (atom_style sphere).

The peer comparison of `clastic bench dem` (docs/dem.md): the same initial state, read by
granular20k.lmp. Usage: granular20k_to_lammps.py CSV DATA
"""
import sys


def main(src, dst):
    with open(src) as f:
        head = f.readline().split()
        # "# box xlo xhi ylo yhi zlo zhi periodic xyz"
        lo_hi = [float(v) for v in head[2:8]]
        f.readline()  # column names
        rows = [line.strip().split(",") for line in f if line.strip()]
    with open(dst, "w") as o:
        o.write(f"granular20k initial state from {src}\n\n{len(rows)} atoms\n1 atom types\n\n")
        for k, axis in enumerate("xyz"):
            o.write(f"{lo_hi[2 * k]!r} {lo_hi[2 * k + 1]!r} {axis}lo {axis}hi\n")
        o.write("\nAtoms # sphere\n\n")
        for r in rows:  # id x y z radius density vx vy vz
            o.write(f"{r[0]} 1 {2 * float(r[4])!r} {r[5]} {r[1]} {r[2]} {r[3]}\n")
        o.write("\nVelocities\n\n")
        for r in rows:
            o.write(f"{r[0]} {r[6]} {r[7]} {r[8]} 0 0 0\n")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
