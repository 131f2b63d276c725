#!/usr/bin/python3
"""Figures of `clastic lab` records (docs/lab-tests.md).

    plot_soil.py [--oedometer R.h5] [--isotropic R.h5] [--fan R.h5] [-o DIR]
                 [--levels 0.8 2 5 10]

--oedometer  a 1D record: K0 against sigma_v, sigma_v against eps_v, breakage against sigma_v
--isotropic  an isotropic record: e (macro) against log p, breakage against p
--fan        a record with /probes: p-q paths with contours of further breakage (percentage
             points of all bonds since the probes' start, linear interpolation along each path)
             and an ellipse q^2 = M^2 p (pc - p) fitted to each contour by linear least squares
             in (M^2, M^2 pc) (lessons.md, calibration); q against eps_q; eps_v against breakage;
             q against eps_v.
Each figure is written as PNG into DIR (default: the working directory).
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MPA = 1e-6


def series(group):
    return {k: group[k][()] for k in group.keys()}


def save(fig, outdir, name):
    path = os.path.join(outdir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print("wrote", path)


def oedometer(path, outdir):
    with h5py.File(path, "r") as f:
        s = series(f["series"])
        stype = [t.decode() if isinstance(t, bytes) else t for t in f["stages/stage_type"][()]]
        first, last = f["stages/first_row"][()], f["stages/last_row"][()]
    k = stype.index("oedometer")
    r = slice(int(first[k]), int(last[k]) + 1)
    sv = s["sigma_v"][r] * MPA
    fig, ax = plt.subplots(1, 3, figsize=(13, 4))
    ax[0].plot(sv, s["k0"][r], lw=1)
    ax[0].axhline(0.5, ls=":", c="gray", label="1 - sin 30 deg (paper's plateau)")
    ax[0].set(xlabel="sigma_v [MPa]", ylabel="K0 = sigma_h / sigma_v", ylim=(0, 1.2))
    ax[0].legend()
    ax[1].plot(s["eps_v"][r] - s["eps_v"][r][0], sv, lw=1)
    ax[1].set(xlabel="eps_v (from the stage start)", ylabel="sigma_v [MPa]")
    ax[2].plot(sv, 100 * s["breakage"][r], lw=1)
    ax[2].set(xlabel="sigma_v [MPa]", ylabel="bonds broken [%]")
    fig.suptitle(os.path.basename(path) + ": 1D compression")
    save(fig, outdir, "soil_1d.png")


def isotropic(path, outdir):
    with h5py.File(path, "r") as f:
        s = series(f["series"])
    ok = s["p"] > 0
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].semilogx(s["p"][ok] * MPA, s["e_macro"][ok], lw=1)
    ax[0].set(xlabel="p [MPa]", ylabel="e (grains as spheres of D)")
    ax[1].plot(s["p"][ok] * MPA, 100 * s["breakage"][ok], lw=1)
    ax[1].set(xlabel="p [MPa]", ylabel="bonds broken [%]")
    fig.suptitle(os.path.basename(path) + ": isotropic loading and unloading")
    save(fig, outdir, "soil_isotropic.png")


def contour_points(probes, level, of_intact=False):
    """Where each path first reaches `level` (fraction) of further breakage, interpolated:
    of all bonds (percentage points), or with `of_intact` of the bonds intact at the path's
    start (the basis of a fan's `breakage_count: intact` stop)."""
    pts = []
    for s in probes.values():
        db = s["breakage"] - s["breakage"][0]
        if of_intact:
            db = db / (1.0 - s["breakage"][0])
        k = np.nonzero(db >= level)[0]
        if len(k) == 0:
            continue
        k = k[0]
        if k == 0:
            pts.append((s["p"][0], s["q"][0]))
            continue
        t = (level - db[k - 1]) / (db[k] - db[k - 1]) if db[k] > db[k - 1] else 1.0
        pts.append((s["p"][k - 1] + t * (s["p"][k] - s["p"][k - 1]),
                    s["q"][k - 1] + t * (s["q"][k] - s["q"][k - 1])))
    return np.array(pts)


def fit_ellipse(pts):
    """q^2 = M^2 pc p - M^2 p^2: linear least squares in a = M^2 pc, b = M^2."""
    if len(pts) < 2:
        return None
    p, q = pts[:, 0], pts[:, 1]
    A = np.column_stack([p, -p * p])
    (a, b), *_ = np.linalg.lstsq(A, q * q, rcond=None)
    if b <= 0 or a <= 0:
        return None
    return np.sqrt(b), a / b  # M, pc


def fan(path, outdir, levels, replace_from=None, of_intact=False):
    """Probe paths with further-breakage contours. `replace_from`: another fan record whose
    probes replace those of the same name (a probe rerun, e.g. at a slower rate); `of_intact`:
    contour levels as fractions of the bonds intact at the start (else of all bonds)."""
    with h5py.File(path, "r") as f:
        names = sorted(f["probes"].keys())
        probes = {n: series(f["probes"][n]["series"]) for n in names}
        reasons = {n: f["probes"][n].attrs["stop_reason"] for n in names}
    if replace_from:
        with h5py.File(replace_from, "r") as f:
            for n in f["probes"].keys():
                probes[n] = series(f["probes"][n]["series"])
                reasons[n] = f"{f['probes'][n].attrs['stop_reason']}, rerun"
    fig, ax = plt.subplots(figsize=(9.5, 6))
    for n, s in probes.items():
        ax.plot(s["p"] * MPA, s["q"] * MPA, lw=1, label=f"{n} ({reasons[n]})")
        ax.annotate(n, (s["p"][-1] * MPA, s["q"][-1] * MPA))
    for lv in levels:
        pts = contour_points(probes, lv / 100, of_intact)
        if len(pts) == 0:
            continue
        ax.plot(pts[:, 0] * MPA, pts[:, 1] * MPA, "o", ms=4, c="k")
        fit = fit_ellipse(pts)
        if fit:
            M, pc = fit
            pp = np.linspace(0, pc, 200)
            ax.plot(pp * MPA, M * np.sqrt(np.maximum(pp * (pc - pp), 0)) * MPA, "--", lw=0.8,
                    label=f"{lv:g} %{' of intact' if of_intact else ''}: M = {M:.2f}, "
                          f"pc = {pc * MPA:.1f} MPa")
    ax.set(xlabel="p [MPa]", ylabel="q [MPa]", title="probe paths and further-breakage contours")
    ax.set_xlim(left=0)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save(fig, outdir, "soil_probes_pq.png")

    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    for n, s in probes.items():
        ax[0].plot(s["eps_q"], s["q"] * MPA, lw=1, label=n)
        ax[1].plot(100 * (s["breakage"] - s["breakage"][0]), s["eps_v"], lw=1, label=n)
        ax[2].plot(s["eps_v"], s["q"] * MPA, lw=1, label=n)
    ax[0].set(xlabel="eps_q (from the probe start)", ylabel="q [MPa]")
    ax[1].set(xlabel="further breakage [% of all bonds]", ylabel="eps_v (from the probe start)")
    ax[2].set(xlabel="eps_v (from the probe start)", ylabel="q [MPa]")
    for a in ax:
        a.legend(fontsize=7)
    save(fig, outdir, "soil_probes_strains.png")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--oedometer")
    ap.add_argument("--isotropic")
    ap.add_argument("--fan")
    ap.add_argument("-o", "--outdir", default=".")
    ap.add_argument("--levels", type=float, nargs="+", default=[0.8, 2, 5, 10],
                    help="contour levels of further breakage [percentage points]")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    if a.oedometer:
        oedometer(a.oedometer, a.outdir)
    if a.isotropic:
        isotropic(a.isotropic, a.outdir)
    if a.fan:
        fan(a.fan, a.outdir, a.levels)
    if not (a.oedometer or a.isotropic or a.fan):
        ap.error("give at least one of --oedometer, --isotropic, --fan")


if __name__ == "__main__":
    main()
