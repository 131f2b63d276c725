"""`clastic-plot fem`: the monitor curves of a `clastic fem` record (docs/fem.md, Outputs).

Panels: the load on the monitor face against its settlement (for a footing mesh the mean
bearing pressure against settlement / B: the half model's load over the half width for a
strip, the total force over pi R^2 for a circular footing, the quarter model's over (B/2)^2 for
a square one); the volume-averaged p-q path; q and eps_v against eps_q; each stress-path
control's pressure (series/control_pressure); and, from final/, the last converged state per
cell: the plastic shear strain eps_q^p with the yielding points and, with a breakage model, the
breakage. With --element RECORD, an element-test record is drawn beside the volume averages
(the homogeneous specimen against the driver, docs/fem.md)."""
import os

import numpy as np

from . import figures, records
from .figures import MPA


def data(path):
    """{name, status, message, series {load_factor, load, settlement, p, q, eps_q, eps_v, ...},
    control_pressure (n x controls or None), control_columns, final {position, yielding, p, q,
    eps_q_p, (breakage, pc)} or None, shape, half_width, axisymmetric, dim, pressure (the mean
    bearing pressure of a footing, else None), loaded_length}."""
    with records.open_record(path) as f:
        records.require_kind(f, path, ("fem",), "fem")
        a = records.attrs(f)
        s = records.group_arrays(f["series"])
        cp = s.pop("control_pressure", None)
        cols = records.attrs(f["series/control_pressure"]).get("columns", "") if cp is not None \
            else ""
        final = records.group_arrays(f["final"]) if "final" in f else None
        params = records.parameters(f)
    shape = params.get("mesh.shape", "box")
    hw = float(params.get("mesh.footing_half_width", "nan"))
    axi = params.get("mesh.axisymmetric", "false") == "true"
    dim = int(float(params.get("mesh.dim", "2")))
    pressure = None
    if shape == "footing" and "load" in s and np.isfinite(hw):
        area = np.pi * hw ** 2 if axi else (hw ** 2 if dim == 3 else hw)
        pressure = s["load"] / area
    if cp is not None and cp.ndim == 1:
        cp = cp[:, None]
    return {"name": os.path.basename(path), "status": a.get("status", ""),
            "message": a.get("message", ""), "series": s, "control_pressure": cp,
            "control_columns": cols, "final": final, "shape": shape, "half_width": hw,
            "axisymmetric": axi, "dim": dim, "pressure": pressure}


def element_series(path):
    with records.open_record(path) as f:
        records.require_kind(f, path, ("element_test",), "fem --element")
        return records.group_arrays(f["series"])


def relative_difference(fe, driver):
    """max |FE - driver| / max |driver| over the common rows (the FE steps are the driver's
    increments when both inputs use the same ones, docs/fem.md)."""
    n = min(len(fe), len(driver))
    return float(np.max(np.abs(fe[:n] - driver[:n])) / max(np.max(np.abs(driver[:n])), 1e-300))


def panel_count(d):
    n = 4
    n += 1 if d["control_pressure"] is not None else 0
    if d["final"] is not None and "position" in d["final"]:
        n += 1 + (1 if "breakage" in d["final"] else 0)
    return n


def draw_into(axes, d, element=None):
    it = iter(axes)
    s = d["series"]
    ax = next(it)
    if d["pressure"] is not None:
        b = 2 * d["half_width"]
        ax.plot(100 * s["settlement"] / b, d["pressure"] / 1e3, "o-", ms=3)
        kind = "circular" if d["axisymmetric"] else ("square" if d["dim"] == 3 else "strip")
        ax.set(xlabel="settlement / B [%]", ylabel="mean bearing pressure [kPa]",
               title=f"{kind} footing, B = {b:g} m ({d['status']})")
    elif "load" in s:
        ax.plot(1e3 * s["settlement"], s["load"] / 1e3, "o-", ms=3)
        ax.set(xlabel="settlement of the monitor face [mm]", ylabel="load [kN]",
               title=f"monitor face ({d['status']})")
    curves = [("FE (volume averages)", s, "o", dict(ms=3, mfc="none"))]
    if element is not None:
        curves.insert(0, ("element-test driver", element, "-", dict(lw=2)))
    a_pq, a_qe, a_ve = next(it), next(it), next(it)
    for label, x, style, kw in curves:
        every = max(1, len(x["q"]) // 40) if style == "o" else 1
        a_pq.plot(x["p"][::every] * MPA, x["q"][::every] * MPA, style, label=label, **kw)
        a_qe.plot(100 * x["eps_q"][::every], x["q"][::every] * MPA, style, label=label, **kw)
        a_ve.plot(100 * x["eps_q"][::every], 100 * x["eps_v"][::every], style, label=label, **kw)
    a_pq.set(xlabel="p [MPa]", ylabel="q [MPa]", title="p - q")
    a_qe.set(xlabel="eps_q [%]", ylabel="q [MPa]", title="q - eps_q")
    if element is not None:
        d["q_difference"] = relative_difference(s["q"], element["q"])
        a_qe.set_title(f"q - eps_q: max |dq| / max |q| = {d['q_difference']:.1e}")
    a_ve.set(xlabel="eps_q [%]", ylabel="eps_v [%] (compression +)", title="eps_v - eps_q")
    a_pq.legend(fontsize=7)
    if d["control_pressure"] is not None:
        ax = next(it)
        cols = d["control_columns"].split(",") if d["control_columns"] else []
        for k in range(d["control_pressure"].shape[1]):
            name = cols[k].strip() if k < len(cols) else f"control {k}"
            ax.plot(100 * s["eps_q"], d["control_pressure"][:, k] * MPA, lw=1.5, label=name)
        if element is not None and "sigma_r" in element:
            ax.plot(100 * element["eps_q"], element["sigma_r"] * MPA, "--", label="driver sigma_r")
        ax.set(xlabel="eps_q [%]", ylabel="control pressure [MPa]", title="stress-path controls")
        ax.legend(fontsize=7)
    fin = d["final"]
    if fin is not None and "position" in fin:
        pos = np.atleast_2d(fin["position"])
        xl = "r [m]" if d["axisymmetric"] else "x [m]"
        ax = next(it)
        sc = ax.scatter(pos[:, 0], pos[:, 1], c=fin["eps_q_p"], s=12, cmap="viridis", marker="s")
        yes = fin["yielding"] > 0.5
        ax.scatter(pos[yes, 0], pos[yes, 1], s=3, c="r", label="yielding (last step)")
        ax.set(xlabel=xl, ylabel="y [m]", aspect="equal", title="eps_q^p at the end")
        ax.figure.colorbar(sc, ax=ax, label="eps_q^p [-]")
        if yes.any():
            ax.legend(loc="lower right", fontsize=7)
        if "breakage" in fin:
            ax = next(it)
            sb = ax.scatter(pos[:, 0], pos[:, 1], c=100 * fin["breakage"], s=12, cmap="magma",
                            marker="s")
            ax.set(xlabel=xl, ylabel="y [m]", aspect="equal", title="breakage B at the end")
            ax.figure.colorbar(sb, ax=ax, label="B [%]")
    for a in axes:
        a.grid(alpha=0.3)


def figure(d, element=None):
    fig, axes = figures.panels(panel_count(d))
    draw_into(axes, d, element)
    fig.suptitle(f"clastic fem: {d['name']} ({d['status']})")
    return fig


def draw(datas, out, element=None):
    return [figures.save(figure(d, element), figures.numbered(out, k))
            for k, d in enumerate(datas)]


def add_arguments(p):
    p.add_argument("--element", metavar="RECORD",
                   help="an element-test record drawn beside the volume averages")


def main(args):
    el = element_series(args.element) if args.element else None
    return draw([data(r) for r in args.records],
                args.output or figures.default_output(args.records[0], "fem"), el)
