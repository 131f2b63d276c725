#!/usr/bin/env python3
"""Plot an element-test record of `clastic element-test` (docs/element-test.md).

Four panels: the stress path in p-q with the yield surfaces (MCC ellipses
q^2 = M^2 p (pc - p)) at the start and at the end of the test, and at each stage start where pc
changed; q against eps_q; e against ln p; eps_v against eps_q. Stages are coloured alike in
every panel.

    /usr/bin/python3 examples/plot_element_test.py record.h5 -o record.png
"""
import argparse
import sys

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as exc:  # a clear message instead of a traceback (clastic --plot relays it)
    sys.stderr.write(
        f"plot_element_test.py: {exc.name or exc} is missing; install python3 with matplotlib, "
        "h5py and numpy (Debian: apt-get install python3-matplotlib python3-h5py)\n"
    )
    sys.exit(3)


def ellipse(M, pc, n=200):
    """Upper and lower branches of q^2 = M^2 p (pc - p) for p in [0, pc]."""
    p = pc * (1 - np.cos(np.linspace(0, np.pi, n))) / 2  # denser near the apexes
    q = M * np.sqrt(np.maximum(p * (pc - p), 0))
    return p, q


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("record", help="HDF5 record of clastic element-test")
    ap.add_argument("-o", "--output", default=None, help="PNG to write (default: record .png)")
    a = ap.parse_args()
    out = a.output or a.record.rsplit(".", 1)[0] + ".png"

    with h5py.File(a.record, "r") as f:
        s = {k: f["series"][k][:] for k in ("p", "q", "eps_q", "eps_v", "e", "pc", "stage")}
        attrs = f["parameters"].attrs
        M = float(attrs["material.M"])
        # The yield ellipse's own aspect ratio (breakage_cam_clay's M_yield; MCC: M).
        My = float(attrs["material.M_yield"]) if "material.M_yield" in attrs else M
        types = [t.decode() if isinstance(t, bytes) else str(t) for t in f["stages/stage_type"][:]]
        status = f["stages/stage_status"][:]
        source = f.attrs["input_file"]
        source = source.decode() if isinstance(source, bytes) else str(source)

    MPa = 1e-6
    p, q, pc = s["p"] * MPa, s["q"] * MPa, s["pc"] * MPa
    eq, ev, stage = s["eps_q"] * 100, s["eps_v"] * 100, s["stage"]
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(types), 1)))

    fig, ax = plt.subplots(2, 2, figsize=(11, 8.5))
    (a_pq, a_qe), (a_ep, a_ve) = ax

    extension = q.min() < -1e-9 * max(abs(q).max(), 1e-30)  # draw the q < 0 half only if used
    # Yield surfaces: initial, at each stage start where pc moved, final.
    starts = [int(np.argmax(stage == k)) - 1 for k in range(len(types)) if np.any(stage == k)]
    drawn = []
    for i in starts:
        if all(abs(pc[i] - d) > 1e-3 * pc[i] for d in drawn + [pc[0], pc[-1]]):
            ep, eqq = ellipse(My, pc[i])
            a_pq.plot(ep, eqq, ":", color="0.6", lw=0.8)
            if extension:
                a_pq.plot(ep, -eqq, ":", color="0.6", lw=0.8)
            drawn.append(pc[i])
    for pcv, style, label in ((pc[0], "--", "initial yield surface"), (pc[-1], "-", "final yield surface")):
        ep, eqq = ellipse(My, pcv)
        a_pq.plot(ep, eqq, style, color="0.35", lw=1.0, label=label)
        if extension:
            a_pq.plot(ep, -eqq, style, color="0.35", lw=1.0)
    pmax = max(p.max(), pc.max()) * 1.05
    a_pq.plot([0, pmax], [0, M * pmax], "-.", color="firebrick", lw=0.8, label=f"CSL q = {M:g} p")
    if extension:
        a_pq.plot([0, pmax], [0, -M * pmax], "-.", color="firebrick", lw=0.8)

    for k, name in enumerate(types):
        m = stage == k
        if not np.any(m):
            continue
        # Include the last point of the previous stage so the curves join.
        idx = np.flatnonzero(m)
        idx = np.concatenate(([idx[0] - 1], idx)) if idx[0] > 0 else idx
        lab = f"{k + 1}: {name}" + ("" if status[k] == 0 else " (stopped)")
        kw = dict(color=colours[k], lw=1.6, label=lab)
        a_pq.plot(p[idx], q[idx], **kw)
        a_qe.plot(eq[idx], q[idx], **kw)
        a_ep.plot(p[idx], s["e"][idx], **kw)
        a_ve.plot(eq[idx], ev[idx], **kw)
    a_pq.plot(p[0], q[0], "ko", ms=4)

    qtop = 0.6 * M * pmax
    a_pq.set(xlabel="p' [MPa]", ylabel="q [MPa]", title="stress path and yield surfaces",
             xlim=(0, pmax), ylim=(-qtop if extension else 0, qtop))
    a_pq.set_aspect("equal", adjustable="box")
    a_pq.legend(fontsize=7, loc="upper left")
    a_qe.set(xlabel="eps_q [%]", ylabel="q [MPa]", title="deviator stress against shear strain")
    a_ep.set_xscale("log")
    a_ep.set(xlabel="p' [MPa] (log scale)", ylabel="e", title="compression: e against ln p'")
    a_ve.set(xlabel="eps_q [%]", ylabel="eps_v [%] (compression +)", title="volume change")
    a_qe.legend(fontsize=7)
    for x in ax.flat:
        x.grid(True, lw=0.3)
    fig.suptitle(f"clastic element test: {source}", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(out)


if __name__ == "__main__":
    main()
