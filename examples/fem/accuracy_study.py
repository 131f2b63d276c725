#!/usr/bin/env python3
"""What accuracy costs: the strip footing of footing.yaml on meshes h (nx = 8, 16, 32 with
ny = 3/4 nx), Q1 and Q2, and with fixed load steps (of the load factor, the pseudo-time);
error of the footing load at the final settlement (0.1 B) against the finest run (Q2,
nx = 32, load step 0.0125), and wall time; the step-size error alone against the same mesh
with the smallest load step.

    python3 accuracy_study.py --clastic ../../build-fem/app/clastic -o ../../docs/figures/fem_accuracy.png
Writes the table (Markdown) to stdout.
"""
import argparse
import os
import re
import subprocess
import tempfile
import time

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))


def run(clastic, degree, nx, load_step, work):
    base = open(os.path.join(HERE, "footing.yaml")).read()
    y = re.sub(r"degree: \d", f"degree: {degree}", base)
    y = re.sub(r"nx: \d+, ny: \d+", f"nx: {nx}, ny: {3 * nx // 4}", y)
    y = re.sub(r"loading: \{[^}]*\}", f"loading: {{load_factor_end: 1, load_step: {load_step}, load_step_max: {load_step}, growth: 1, load_step_min: 1.0e-6}}", y)
    name = f"q{degree}_n{nx}_step{load_step}"
    y = re.sub(r"output: \{[^}]*\}", f"output: {{directory: {work}, basename: {name}, monitor_face: footing, vtu: false}}", y)
    path = os.path.join(work, name + ".yaml")
    open(path, "w").write(y)
    t0 = time.perf_counter()
    subprocess.run([clastic, "fem", path, "-q"], check=True)
    wall = time.perf_counter() - t0
    with h5py.File(os.path.join(work, name + ".h5"), "r") as f:
        return dict(degree=degree, nx=nx, load_step=load_step, load=float(f["series/load"][-1]),
                    dofs=int(f.attrs["dofs"]), steps=len(f["series/load"]) - 1, wall=wall)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clastic", required=True)
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="fem_accuracy_")
    ref = run(a.clastic, 2, 32, 0.0125, work)
    mesh = [run(a.clastic, d, n, 0.025, work) for d in (1, 2) for n in (8, 16, 32)]
    steps = [run(a.clastic, 2, 16, load_step, work) for load_step in (0.2, 0.1, 0.05, 0.025, 0.0125)]
    print(f"reference: Q2, nx = 32, load step 0.0125: load {ref['load']:.2f} N/m "
          f"({ref['dofs']} unknowns, {ref['wall']:.1f} s)\n")
    print("| element | nx | load step | unknowns | steps | load [N/m] | error vs reference | wall [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for r in mesh + steps:
        r["err"] = abs(r["load"] - ref["load"]) / ref["load"]
        print(f"| Q{r['degree']} | {r['nx']} | {r['load_step']} | {r['dofs']} | {r['steps']} | "
              f"{r['load']:.2f} | {r['err']:.2e} | {r['wall']:.2f} |")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for d, m in ((1, "o-"), (2, "s-")):
        rs = [r for r in mesh if r["degree"] == d]
        ax[0].loglog([r["wall"] for r in rs], [r["err"] for r in rs], m, label=f"Q{d}, load step 0.025")
    ax[0].loglog([r["wall"] for r in steps], [r["err"] for r in steps], "^--", label="Q2 nx = 16, load step varied")
    ax[0].set(xlabel="wall time [s]", ylabel="relative error of the footing load", title="accuracy vs time")
    ax[0].legend()
    # The step-size error alone: against the same mesh with the smallest load step.
    fine = steps[-1]["load"]
    ax[1].loglog([r["load_step"] for r in steps[:-1]], [abs(r["load"] - fine) / fine for r in steps[:-1]], "^-")
    ax[1].set(xlabel="load step (settlement 0.2 m at load factor 1)", ylabel="relative difference",
              title=f"step size (Q2, nx = 16) vs load step {steps[-1]['load_step']} on the same mesh")
    for x in ax:
        x.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"\nwrote {a.output}")


if __name__ == "__main__":
    main()
