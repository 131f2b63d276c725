#!/usr/bin/python3
"""Weibull plot of grain crushing strengths from Clastic records (seed paper, Fig. 2).

Plots ln(-ln P_s) against ln(sigma) for each record given, with the rank-estimator line
(least squares, P_s,i = i / (N + 1), i = 1 strongest) and the maximum-likelihood line, and
states m, sigma0 (with the likelihood intervals) and R^2 in the legend. Reads the layout
written by clastic::dem::write_weibull (docs/grains.md):

    /weibull/rank/{strength, survival_probability, weibull_modulus, weibull_scale, r_squared}
    /weibull/mle/{weibull_modulus, weibull_scale, weibull_modulus_ci, weibull_scale_ci}

Usage: /usr/bin/python3 examples/plot_weibull.py RECORD.h5 [RECORD.h5 ...] [-o weibull.png]
       [--group weibull] [--label NAME ...]
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path, group):
    with h5py.File(path, "r") as f:
        r, m = f[group]["rank"], f[group]["mle"]
        return {
            "sigma": r["strength"][()],
            "ps": r["survival_probability"][()],
            "m_rank": float(r["weibull_modulus"][0]),
            "s0_rank": float(r["weibull_scale"][0]),
            "r2": float(r["r_squared"][0]),
            "m_mle": float(m["weibull_modulus"][0]),
            "s0_mle": float(m["weibull_scale"][0]),
            "m_ci": m["weibull_modulus_ci"][()],
            "s0_ci": m["weibull_scale_ci"][()],
            "conf": float(m.attrs.get("confidence", 0.95)),
            "unit": r["strength"].attrs.get("unit", "Pa"),
        }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("records", nargs="+")
    ap.add_argument("-o", "--output", default="weibull.png")
    ap.add_argument("--group", default="weibull")
    ap.add_argument("--label", nargs="*", help="one legend label per record")
    a = ap.parse_args()

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for k, path in enumerate(a.records):
        d = read(path, a.group)
        unit = d["unit"].decode() if isinstance(d["unit"], bytes) else str(d["unit"])
        # Plot in MPa when the record is in Pa: ln sigma only shifts, slopes are unchanged.
        scale, shown = (1e6, "MPa") if unit == "Pa" else (1.0, unit)
        x = np.log(d["sigma"] / scale)
        y = np.log(-np.log(d["ps"]))
        name = a.label[k] if a.label and k < len(a.label) else path
        pts = ax.plot(x, y, "o", ms=4, mfc="none", label=f"{name} (N = {len(x)})")[0]
        xx = np.linspace(x.min(), x.max(), 50)
        # ln(-ln P_s) = m (ln sigma - ln sigma0)
        ax.plot(xx, d["m_rank"] * (xx - np.log(d["s0_rank"] / scale)), "-", color=pts.get_color(),
                label=f"rank: m = {d['m_rank']:.2f}, $\\sigma_0$ = {d['s0_rank'] / scale:.3g} "
                      f"{shown}, $R^2$ = {d['r2']:.3f}")
        pct = round(100 * d["conf"])
        ax.plot(xx, d["m_mle"] * (xx - np.log(d["s0_mle"] / scale)), "--", color=pts.get_color(),
                label=f"ML: m = {d['m_mle']:.2f} [{d['m_ci'][0]:.2f}, {d['m_ci'][1]:.2f}], "
                      f"$\\sigma_0$ = {d['s0_mle'] / scale:.3g} [{d['s0_ci'][0] / scale:.3g}, "
                      f"{d['s0_ci'][1] / scale:.3g}] {shown} ({pct} %)")
    ax.set_xlabel(f"ln($\\sigma$ / {shown}),  $\\sigma = F / D^2$")
    ax.set_ylabel("ln(-ln $P_s$)")
    ax.set_title("Weibull plot of grain crushing strengths")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(a.output, dpi=150)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
