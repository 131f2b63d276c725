#!/usr/bin/env python3
"""Overlay a homogeneous FE specimen (clastic fem record) on the element-test driver (clastic
element-test record): q - eps_q, the p - q path, and eps_v - eps_q; with a stress-path control,
also its pressure (series/control_pressure) against the driver's radial stress sigma_r.

    python3 plot_specimen.py out/specimen_drained.h5 out/element_drained.h5 -o fig.png
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def series(path, names):
    with h5py.File(path, "r") as f:
        return {k: np.asarray(f["series"][k][:]) for k in names}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fem")
    ap.add_argument("element")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    names = ("p", "q", "eps_q", "eps_v")
    fe, el = series(a.fem, names), series(a.element, names)
    with h5py.File(a.fem, "r") as f:
        control = np.asarray(f["series/control_pressure"][:]) if "control_pressure" in f["series"] else None
    with h5py.File(a.element, "r") as f:
        sigma_r = np.asarray(f["series/sigma_r"][:])
    fig, ax = plt.subplots(1, 4 if control is not None else 3, figsize=(17 if control is not None else 13, 4))
    every = max(1, len(fe["q"]) // 40)  # FE markers thinned so the driver's line shows
    fe_m = {k: v[::every] for k, v in fe.items()}
    for s, style, label in ((el, "-", "element-test driver"), (fe_m, "o", "FE specimen")):
        kw = dict(ms=3, mfc="none", label=label) if style == "o" else dict(lw=2, label=label)
        ax[0].plot(100 * s["eps_q"], s["q"] / 1e6, style, **kw)
        ax[1].plot(s["p"] / 1e6, s["q"] / 1e6, style, **kw)
        ax[2].plot(100 * s["eps_q"], 100 * s["eps_v"], style, **kw)
    if control is not None:
        # One control: its pressure on the lateral faces is the specimen's radial stress.
        cp = control if control.ndim == 1 else control[:, 0]
        ax[3].plot(100 * el["eps_q"], sigma_r / 1e6, "-", lw=2, label="driver sigma_r")
        ax[3].plot(100 * fe["eps_q"][::every], cp[::every] / 1e6, "o", ms=3, mfc="none",
                   label="FE control pressure")
        m = min(len(cp), len(sigma_r))
        dr = np.max(np.abs(cp[:m] - sigma_r[:m])) / np.max(np.abs(sigma_r[:m]))
        ax[3].set(xlabel="eps_q [%]", ylabel="lateral stress [MPa]",
                  title=f"max |d sigma_r| / max sigma_r = {dr:.1e}")
        print(f"control pressure against the driver's sigma_r: max relative difference {dr:.2e}")
        ax[3].legend()
    ax[0].set(xlabel="eps_q [%]", ylabel="q [MPa]")
    ax[1].set(xlabel="p [MPa]", ylabel="q [MPa]")
    ax[2].set(xlabel="eps_q [%]", ylabel="eps_v [%] (compression +)")
    # Difference, as a number on the figure: the FE steps are the driver's (same increments).
    n = min(len(fe["q"]), len(el["q"]))
    dq = np.max(np.abs(fe["q"][:n] - el["q"][:n])) / np.max(np.abs(el["q"][:n]))
    ax[0].set_title(f"max |dq| / max q = {dq:.1e}")
    for x in ax:
        x.grid(alpha=0.3)
    ax[1].legend()
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"wrote {a.output} (max relative q difference {dq:.2e})")


if __name__ == "__main__":
    main()
