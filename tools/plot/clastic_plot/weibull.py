"""`clastic-plot weibull`: Weibull plot of grain crushing strengths (seed paper, Fig. 2;
docs/grains.md). For each crush record (or any record with the /weibull layout of
write_weibull): ln(-ln P_s) against ln(sigma) of the strengths, strongest first with the rank
estimate P_s,i = i / (N + 1), the rank estimator's least-squares line and the maximum-likelihood
line ln(-ln P_s) = m (ln sigma - ln sigma0), with m, sigma0 (the likelihood intervals) and R^2
from the record."""
import os

import numpy as np

from . import figures, records


def data(path, group="weibull"):
    """{name, sigma, ps, x = ln(sigma / scale), y = ln(-ln P_s), m_rank, s0_rank, r2, m_mle,
    s0_mle, m_ci, s0_ci, conf, scale, unit}: the points and both fitted lines, from the record."""
    with records.open_record(path) as f:
        records.require_layout(f, path)
        if group not in f:
            kind = records.kind_of(f)
            raise records.RecordError(f"{path}: no /{group} group (a record of kind '{kind}'; "
                                      "clastic crush writes it, docs/grains.md)")
        r, m = f[group]["rank"], f[group]["mle"]
        unit = records.text(r["strength"].attrs.get("unit", "Pa"))
        d = {
            "name": os.path.basename(path),
            "sigma": np.asarray(r["strength"][()], dtype=float),
            "ps": np.asarray(r["survival_probability"][()], dtype=float),
            "m_rank": float(r["weibull_modulus"][0]), "s0_rank": float(r["weibull_scale"][0]),
            "r2": float(r["r_squared"][0]),
            "m_mle": float(m["weibull_modulus"][0]), "s0_mle": float(m["weibull_scale"][0]),
            "m_ci": np.asarray(m["weibull_modulus_ci"][()], dtype=float),
            "s0_ci": np.asarray(m["weibull_scale_ci"][()], dtype=float),
            "conf": float(records.attrs(m).get("confidence", 0.95)),
            "unit": unit,
        }
    # In MPa when the record is in Pa: ln sigma only shifts, the slopes are unchanged.
    d["scale"], d["shown"] = (1e6, "MPa") if unit == "Pa" else (1.0, unit)
    d["x"] = np.log(d["sigma"] / d["scale"])
    d["y"] = np.log(-np.log(d["ps"]))
    return d


def line(m, s0, scale, x):
    """ln(-ln P_s) = m (ln sigma - ln sigma0) at x = ln(sigma / scale)."""
    return m * (x - np.log(s0 / scale))


def draw_axes(ax, datas, labels=None):
    shown = datas[0]["shown"] if datas else "MPa"
    for k, d in enumerate(datas):
        name = labels[k] if labels and k < len(labels) else d["name"]
        pts = ax.plot(d["x"], d["y"], "o", ms=4, mfc="none", label=f"{name} (N = {len(d['x'])})")[0]
        xx = np.linspace(d["x"].min(), d["x"].max(), 50)
        ax.plot(xx, line(d["m_rank"], d["s0_rank"], d["scale"], xx), "-", color=pts.get_color(),
                label=f"rank: m = {d['m_rank']:.2f}, $\\sigma_0$ = {d['s0_rank'] / d['scale']:.3g} "
                      f"{d['shown']}, $R^2$ = {d['r2']:.3f}")
        ax.plot(xx, line(d["m_mle"], d["s0_mle"], d["scale"], xx), "--", color=pts.get_color(),
                label=f"ML: m = {d['m_mle']:.2f} [{d['m_ci'][0]:.2f}, {d['m_ci'][1]:.2f}], "
                      f"$\\sigma_0$ = {d['s0_mle'] / d['scale']:.3g} [{d['s0_ci'][0] / d['scale']:.3g}, "
                      f"{d['s0_ci'][1] / d['scale']:.3g}] {d['shown']} ({round(100 * d['conf'])} %)")
    ax.set_xlabel(f"ln($\\sigma$ / {shown}),  $\\sigma = F / D^2$")
    ax.set_ylabel("ln(-ln $P_s$)")
    ax.set_title("Weibull plot of grain crushing strengths")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")


def draw(datas, out, labels=None):
    fig, ax = figures.plt.subplots(figsize=(6.4, 4.8))
    draw_axes(ax, datas, labels)
    return figures.save(fig, out)


def add_arguments(p):
    p.add_argument("--group", default="weibull", help="the group holding rank/ and mle/")
    p.add_argument("--label", nargs="*", help="one legend label per record")


def main(args):
    return draw([data(r, args.group) for r in args.records],
                args.output or figures.default_output(args.records[0], "weibull"), args.label)
