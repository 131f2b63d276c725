#!/usr/bin/env python3
"""Load-settlement curve and yielded zone of the strip or circular footing (clastic fem record).

    python3 plot_footing.py out/footing.h5 -o fig.png [--half-width 1.0] [--circular]
With a breakage model (material.model: breakage_cam_clay) a third panel shows the breakage B
per cell at the end (final/breakage): where the grains crush.
Strip: the record holds the half model (symmetry at x = 0): the mean bearing pressure under the
full footing is the load on the half footing divided by the half width. Circular (axisymmetric
record, x = r): the load is the total force, the mean pressure load / (pi R^2).
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("record")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--half-width", type=float, default=1.0, help="B/2 (or the radius) [m]")
    ap.add_argument("--circular", action="store_true", help="axisymmetric circular footing")
    a = ap.parse_args()
    with h5py.File(a.record, "r") as f:
        load = f["series/load"][:]
        s = f["series/settlement"][:]
        pos = f["final/position"][:]
        yl = f["final/yielding"][:]
        eq = f["final/eps_q_p"][:]
        br = f["final/breakage"][:] if "final/breakage" in f else None
        status = f.attrs["status"]
        status = status.decode() if isinstance(status, bytes) else str(status)
    b = 2 * a.half_width
    if a.circular:
        qb = load / (np.pi * a.half_width**2) / 1e3  # kPa, total force over the footing area
    else:
        qb = load / a.half_width / 1e3  # kPa, per unit length of the strip
    panels = 3 if br is not None else 2
    fig, ax = plt.subplots(1, panels, figsize=(6 * panels, 4.5),
                           gridspec_kw={"width_ratios": [1, 1.4, 1.4][:panels]})
    ax[0].plot(100 * s / b, qb, "o-", ms=3)
    ax[0].set(xlabel="settlement / B [%]", ylabel="mean bearing pressure [kPa]",
              title=f"{'circular' if a.circular else 'strip'} footing, B = {b:g} m ({status})")
    ax[0].grid(alpha=0.3)
    sc = ax[1].scatter(pos[:, 0], pos[:, 1], c=eq, s=12, cmap="viridis", marker="s")
    yes = yl > 0.5
    ax[1].scatter(pos[yes, 0], pos[yes, 1], s=3, c="r", label="yielding (last step)")
    ax[1].set(xlabel="r [m]" if a.circular else "x [m]", ylabel="y [m]", aspect="equal",
              title="plastic shear strain eps_q^p, yielding points")
    fig.colorbar(sc, ax=ax[1], label="eps_q^p [-]")
    ax[1].legend(loc="lower right")
    if br is not None:
        sb = ax[2].scatter(pos[:, 0], pos[:, 1], c=100 * br, s=12, cmap="magma", marker="s")
        ax[2].set(xlabel=ax[1].get_xlabel(), ylabel="y [m]", aspect="equal",
                  title="breakage B at the end (fraction of bonds broken)")
        fig.colorbar(sb, ax=ax[2], label="B [%]")
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"wrote {a.output}: {len(load) - 1} steps, final bearing pressure {qb[-1]:.1f} kPa "
          f"at s/B = {100 * s[-1] / b:.2f} %"
          + (f", breakage {100 * br.min():.2f} to {100 * br.max():.2f} %" if br is not None else ""))


if __name__ == "__main__":
    main()
