#!/usr/bin/python3
"""Tests of clastic-plot (docs/plotting.md), one per figure kind; ctest runs each as its own
test (tests/plot/CMakeLists.txt):

    test_plot.py --plot CLASTIC_PLOT --package DIR --work DIR [--clastic EXE --data DIR] NAME

`make` writes the records (the fixture); every other NAME runs `clastic-plot` on them, checks
that the figure file is written (a PNG or HTML, not empty) and that the arrays the module plots
are the record's."""
import argparse
import os
import re
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import records as test_records  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"
A = None  # the parsed command line


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


def same(a, b, what, rtol=0.0):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    check(a.shape == b.shape, f"{what}: shape {a.shape} against {b.shape}")
    if rtol == 0.0:
        check(np.array_equal(a, b, equal_nan=True), f"{what}: values differ")
    else:
        check(np.allclose(a, b, rtol=rtol, atol=0), f"{what}: {a} against {b} (rtol {rtol})")


def work(*p):
    return os.path.join(A.work, *p)


def plot(*args, expect=0):
    """Run clastic-plot; its exit code must be `expect`. Returns stdout + stderr."""
    r = subprocess.run([A.plot, *args], capture_output=True, text=True)
    out = r.stdout + r.stderr
    check(r.returncode == expect, f"clastic-plot {' '.join(args)}: exit {r.returncode}, "
                                  f"expected {expect}\n{out}")
    return out


def png(path):
    check(os.path.isfile(path), f"{path} was not written")
    with open(path, "rb") as fh:
        head = fh.read(8)
    check(head == PNG and os.path.getsize(path) > 1000, f"{path} is not a PNG figure")


def fresh(path):
    if os.path.exists(path):
        os.remove(path)
    return path


def series(path, group="series"):
    with h5py.File(path, "r") as f:
        return {k: f[group][k][()] for k in f[group].keys()}


# ---------------------------------------------------------------------------------------------

def test_lab():
    from clastic_plot import lab
    rec = work("lab_demo.h5")
    out = fresh(work("out", "lab.png"))
    plot("lab", rec, "-o", out)
    png(out)
    d = lab.data(rec)
    with h5py.File(rec, "r") as f:
        for n in f["probes"].keys():
            same(d["probes"][n]["q"], f[f"probes/{n}/series/q"][()], f"probe {n} q")
            same(d["probes"][n]["eps_q"], f[f"probes/{n}/series/eps_q"][()], f"probe {n} eps_q")
        types = [t.decode() for t in f["stages/stage_type"][()]]
        first, last = f["stages/first_row"][()], f["stages/last_row"][()]
        rows = np.concatenate([np.arange(int(first[k]), int(last[k]) + 1)
                               for k, t in enumerate(types) if t == "isotropic"])
        p = f["series/p"][()][rows]
        same(d["isotropic"]["p"], p[p > 0], "isotropic p")
        same(d["isotropic"]["e"], f["series/e_macro"][()][rows][p > 0], "isotropic e")
        # Each contour point lies on its probe between the rows where the further breakage
        # (points basis) passes the level.
        for level, pts in zip(d["contours"]["levels"], d["contours"]["points"]):
            check(len(pts) > 0, f"no contour point at {level}")
            for c in pts:
                s = f[f"probes/{c['probe']}/series"]
                db = s["breakage"][()] - s["breakage"][0]
                k = int(np.argmax(db >= level))
                check(k > 0 and db[k - 1] < level <= db[k], f"crossing row of {c['probe']}")
                t = (level - db[k - 1]) / (db[k] - db[k - 1])
                same(c["p"], s["p"][k - 1] + t * (s["p"][k] - s["p"][k - 1]), "crossing p", 1e-12)
    # A record of another kind is refused, naming the command that reads it.
    msg = plot("lab", work("calibration.h5"), "-o", work("out", "x.png"), expect=2)
    check("clastic-plot calibration" in msg, msg)


def test_k0():
    from clastic_plot import k0
    out = fresh(work("out", "k0.png"))
    plot("k0", work("lab_1d.h5"), work("oedometer.h5"), "-o", out)
    png(out)
    d = k0.data(work("lab_1d.h5"))
    s = series(work("lab_1d.h5"))
    # The 1D stages are rows 19..99 (two stages sharing row 79); the isotropic rows (K0 = 1)
    # are not drawn.
    rows = np.concatenate([np.arange(19, 80), np.arange(79, 100)])
    same(d["k0"], s["k0"][rows], "K0 of the 1D stages")
    same(d["sigma_v"], s["sigma_v"][rows], "sigma_v of the 1D stages")
    check(d["stages"] == ["load_1d", "unload_1d"], d["stages"])
    e = k0.data(work("oedometer.h5"))
    s = series(work("oedometer.h5"))
    rows = np.flatnonzero(s["stage"] >= 1)
    rows = np.concatenate(([rows[0] - 1], rows))
    same(e["k0"], s["k0"][rows], "element-test K0")
    same(e["sigma_v"], s["sigma_a"][rows], "element-test sigma_a")
    check(0 < np.min(e["k0"][1:]) < 1, "normally consolidated K0 below 1")
    plot("k0", work("lab_demo.h5"), "-o", work("out", "x.png"), expect=2)  # no 1D stage


def test_weibull():
    from clastic_plot import weibull
    rec = work("crush.h5")
    out = fresh(work("out", "weibull.png"))
    plot("weibull", rec, "-o", out)
    png(out)
    d = weibull.data(rec)
    with h5py.File(rec, "r") as f:
        s = f["weibull/rank/strength"][()]
        ps = f["weibull/rank/survival_probability"][()]
        m = f["weibull/rank/weibull_modulus"][0]
        s0 = f["weibull/rank/weibull_scale"][0]
        m_ml = f["weibull/mle/weibull_modulus"][0]
    same(d["x"], np.log(s / 1e6), "ln sigma [MPa]")
    same(d["y"], np.log(-np.log(ps)), "ln(-ln P_s)")
    # The drawn lines have the record's moduli as slopes and cross zero at ln sigma0.
    x = np.array([1.0, 3.0])
    for mm, ss, what in ((m, s0, "rank"), (m_ml, d["s0_mle"], "ML")):
        y = weibull.line(mm if what == "rank" else d["m_mle"], ss, d["scale"], x)
        same((y[1] - y[0]) / 2, mm, f"{what} slope", 1e-12)
    same(weibull.line(m, s0, d["scale"], np.log(s0 / 1e6)), 0.0, "line through sigma0")
    plot("weibull", work("element.h5"), "-o", work("out", "x.png"), expect=2)


def test_yield():
    from clastic_plot import yield_surface as ys
    rec = work("calibration.h5")
    out = fresh(work("out", "yield.png"))
    plot("yield", rec, "-o", out)
    png(out)
    d = ys.data(rec)
    with h5py.File(rec, "r") as f:
        c = f["contours"]
        same(d["levels"], c["breakage"][()], "levels")
        same([len(p) for p in d["points"]], c["evaluations"][()], "points per level")
        same(d["shared"]["pc"], c["pc"][()], "drawn pc (shared-M fit)")
        same(d["shared"]["M"], c.attrs["shared_M"], "drawn shared M")
        same([m[1] for m in d["model"]], c["model/pc"][()], "model ellipses' pc")
        same([m[0] for m in d["model"]], c["model/estimate"][()], "model ellipses' M_yield")
        names = [x.decode() for x in f["fit/parameter_name"][()]]
        M = f["fit/estimate"][names.index("M")] if "M" in names else \
            float(f["parameters"].attrs["material.M"])
        same(d["csl_M"], M, "CSL slope")
        # The points drawn are the ones the record's fit used: the ray fit of
        # docs/calibration-contours.md over them gives the record's M and pc again.
        M_fit, pcs = ys.ray_fit(d["points"])
        same(M_fit, c.attrs["shared_M"], "ray fit M of the drawn points", 1e-6)
        same(pcs, c["pc"][()], "ray fit pc of the drawn points", 1e-6)
        for k, pts in enumerate(d["points"]):
            m1, pc1 = ys.ray_fit([pts])
            same([m1, pc1[0]], [c["separate/estimate"][k], c["separate/pc"][k]],
                 f"per-level fit {k}", 1e-6)
    # From the lab record with the same levels: the same points (probes a, f, g reach them;
    # h does not), so the same per-level fits.
    out = fresh(work("out", "yield_lab.png"))
    plot("yield", work("lab_demo.h5"), "--levels", "0.005", "0.01", "-o", out)
    png(out)
    e = ys.data(work("lab_demo.h5"), [0.005, 0.01], "points")
    same(e["shared"]["pc"], d["shared"]["pc"], "lab record: shared fit pc", 1e-6)
    msg = plot("yield", work("lab_demo.h5"), "-o", work("out", "x.png"), expect=2)
    check("--levels" in msg, msg)


def test_calibration():
    from clastic_plot import calibration
    rec = work("calibration.h5")
    out = fresh(work("out", "calibration.png"))
    plot("calibration", rec, "-o", out)
    png(out)
    d = calibration.data(rec)
    with h5py.File(rec, "r") as f:
        check(sorted(d["paths"]) == sorted(f["paths"].keys()), "every path drawn")
        for n, p in d["paths"].items():
            for src in ("observed", "model"):
                for q in ("p", "q", "eps_q", "eps_v", "e", "breakage"):
                    same(p[src][q], f[f"paths/{n}/{src}/{q}"][()], f"{n} {src} {q}")
            check(p["control"] == f[f"paths/{n}"].attrs["control"], f"{n} control")
        names = [x.decode() for x in f["fit/parameter_name"][()]]
        check(d["fit"]["names"] == names, "parameter names")
        same(d["fit"]["estimate"], f["fit/estimate"][()], "estimates")
        same(d["fit"]["lower"], f["fit/lower"][()], "lower ends")
        text = calibration.table_text(d["fit"])
        for n in names:
            check(n in text, f"{n} in the table")


def test_element():
    from clastic_plot import element
    rec = work("element.h5")
    out = fresh(work("out", "element.png"))
    plot("element", rec, "-o", out)
    png(out)
    d = element.data(rec)
    s = series(rec)
    same(d["series"]["q"], s["q"], "q")
    same(d["ellipses"][0], s["pc"][0], "initial yield surface")
    same(d["ellipses"][-1], s["pc"][-1], "final yield surface")
    drawn = np.unique(np.concatenate([r for r in d["stage_runs"] if len(r)]))
    same(drawn, np.arange(len(s["q"])), "every row in a stage curve")
    with h5py.File(rec, "r") as f:
        same(d["M"], float(f["parameters"].attrs["material.M"]), "CSL M")


def test_fem():
    from clastic_plot import fem
    rec = work("fem", "footing.h5") if os.path.exists(work("fem", "footing.h5")) else \
        work("study", "fem", "footing.h5")
    out = fresh(work("out", "fem.png"))
    plot("fem", rec, "--element", work("element.h5"), "-o", out)
    png(out)
    d = fem.data(rec)
    s = series(rec)
    with h5py.File(rec, "r") as f:
        hw = float(f["parameters"].attrs["mesh.footing_half_width"])
        axi = f["parameters"].attrs["mesh.axisymmetric"] in ("true", b"true")
        same(d["final"]["position"], f["final/position"][()], "cell centres")
    check(not axi, "a plane strip footing")
    # Strip, half model: the mean bearing pressure is the half footing's load over B/2.
    same(d["pressure"], s["load"] / hw, "bearing pressure", 1e-15)
    same(d["series"]["q"], s["q"], "q")


def test_compare():
    from clastic_plot import compare
    rec = work("study", "study.h5")
    out = fresh(work("out", "compare.png"))
    plot("compare", rec, "-o", out)
    png(out)
    d = compare.data(rec)
    with h5py.File(rec, "r") as f:
        check(len(d["compare"]) == sum(len(f["compare"][r]) for r in f["compare"]), "items")
        for item in d["compare"]:
            g = f["compare"][item["run"]][item["path"]]
            check(list(item["curves"]) == ["observed", "bcc", "fem_bcc"], list(item["curves"]))
            for src, c in item["curves"].items():
                for q in ("p", "q", "eps_q", "eps_v", "e", "breakage"):
                    same(c[q], g[src][q][()], f"{item['path']} {src} {q}")
        same([e["rms"] for e in d["errors"]], f["errors/rms"][()], "error table rms")
    plot("compare", work("calibration.h5"), "-o", work("out", "x.png"), expect=2)


def test_dem():
    from clastic_plot import dem
    out = fresh(work("out", "dem.png"))
    plot("dem", work("sample.h5"), work("dem_run.h5"), "-o", out)
    png(out)
    png(work("out", "dem_2.png"))
    d = dem.data(work("sample.h5"))
    s = series(work("sample.h5"))
    same(d["series"]["e_macro"], s["e_macro"], "sample e_macro")
    check(d["stages"] == ["placement", "expansion", "strong_bonds", "initial_stress"], "stages")
    # The stage index of each check names its stage: the lines drawn are one per stage present.
    fig = dem.figure(d)
    labels = [ln.get_label() for ln in fig.axes[0].lines]
    check(labels == ["expansion", "strong_bonds", "initial_stress"], labels)
    for ln, k in zip(fig.axes[0].lines, (1, 2, 3)):
        same(ln.get_ydata(), s["e_macro"][s["stage"] == k], f"stage {k} e_macro drawn")
    e = dem.data(work("dem_run.h5"))
    fig = dem.figure(e)
    same(fig.axes[0].lines[0].get_ydata(), series(work("dem_run.h5"))["p"] * 1e-6, "run p drawn")


def test_accuracy():
    """The CSV of clastic bench constitutive (docs/figures/accuracy_cost.csv): the implicit
    line of each panel is the CSV's implicit rows in increment order."""
    import csv
    from clastic_plot import accuracy
    src = os.path.join(A.source, "docs", "figures", "accuracy_cost.csv")
    out = fresh(work("out", "accuracy.png"))
    plot("accuracy", src, "-o", out)
    png(out)
    with open(src, newline="") as fh:
        rows = list(csv.DictReader(fh))
    fig, axes = accuracy.figure(accuracy.data(src))
    for ax, path in zip(axes, ("undrained", "drained")):
        imp = sorted((r for r in rows if r["path"] == path and r["integrator"] == "implicit"
                      and float(r["error"]) == float(r["error"])), key=lambda r: int(r["steps"]))
        check(len(imp) > 0, f"implicit rows of {path}")
        line = ax.lines[0]
        same(line.get_xdata(), [float(r["us_per_path"]) for r in imp], f"{path} time")
        same(line.get_ydata(), [float(r["error"]) for r in imp], f"{path} error")


def html_checks(page):
    """Self-contained: every image is an embedded PNG; the only links are anchors and the
    ParaView folder's files."""
    srcs = re.findall(r'src="([^"]*)"', page)
    check(all(s.startswith("data:image/png;base64,") for s in srcs), "external image")
    hrefs = [h for h in re.findall(r'href="([^"]*)"', page) if not h.startswith("#")]
    check(all("footing_vtu" in h for h in hrefs), f"links beyond the ParaView files: {hrefs}")
    return srcs, hrefs


def test_report():
    from clastic_plot import report
    study = work("study", "study.h5")
    out = fresh(work("study", "report.html"))
    # In this process (the figures are drawn once); the command line is run on the bare study.
    _, sections = report.write(study, out)
    check(os.path.getsize(out) > 10000, f"{out} too small")
    with open(out, encoding="utf-8") as fh:
        page = fh.read()
    srcs, hrefs = html_checks(page)
    check(any(h.endswith("footing.pvd") for h in hrefs), "link to the ParaView files")
    by = {s.key: s for s in sections}
    with h5py.File(study, "r") as f, h5py.File(work("study", "crush.h5"), "r") as cr:
        kinds = [k.decode() for k in f["stages/stage_kind"][()]]
        check(kinds.count("lab") == 3, "three lab stages")
        # One DEM figure per lab stage whose record is a lab record; crush.h5 (a crush record
        # listed as a lab stage) goes to the Weibull section.
        check(len(by["dem"].figures) == 2 and not by["dem"].skipped,
              f"dem: {len(by['dem'].figures)} figures, {by['dem'].skipped}")
        check("crush.h5 is a crush record" in page, "the crush stage's note")
        k0 = by["k0"].figures[0][1]
        check([d["name"] for d in k0] == ["lab_1d.h5"], "K0 from the lab record with 1D stages")
        same(k0[0]["k0"], series(work("study", "lab_1d.h5"))["k0"][
            np.concatenate([np.arange(19, 80), np.arange(79, 100)])], "report K0")
        same(by["weibull"].figures[0][1][0]["x"], np.log(cr["weibull/rank/strength"][()] / 1e6),
             "report Weibull points")
        items = sum(len(f["compare"][r]) for r in f["compare"])
        check(len(by["overlays"].figures) == items, "one overlay figure per path")
        same([r["rms"] for r in by["errors"].figures[0][1]], f["errors/rms"][()], "error table")
        for v in f["fits/bcc/estimate"][()]:
            check(format(v, ".5g") in page, f"estimate {v} in the page")
        ys = by["yield"].figures[0][1]
        with h5py.File(work("study", "calibration.h5"), "r") as c:
            same(ys["shared"]["pc"], c["contours/pc"][()], "report yield pc")
        check(len(by["fem"].figures) == 1, "FE figure")
        wall = f["stages/wall_time"][()]
    check(format(wall.sum(), ".3g") in page, "total wall time")
    check("plot-test" in page and "the study YAML" in page, "inputs")
    check(len(srcs) == sum(len(s.figures) for s in sections if s.key != "errors"),
          "every figure embedded")
    # A study whose parts are missing: written, each absent part said, exit 0.
    bare = fresh(work("study_bare", "report.html"))
    plot("report", work("study_bare", "study.h5"), "-o", bare)
    with open(bare, encoding="utf-8") as fh:
        page = fh.read()
    html_checks(page)
    for why in ("missing_lab.h5", "no /compare", "no /errors", "no /fits", "no /fem",
                "no crush record", "no calibration record", "no lab record with a 1D"):
        check(why in page, f"'{why}' said in the bare report")


def test_cli():
    out = plot("--help")
    for c in ("lab", "k0", "weibull", "yield", "calibration", "element", "fem", "compare",
              "report"):
        check(re.search(rf"^\s+{c}\s", out, re.M), f"{c} in --help")
    msg = plot("lab", work("no_such.h5"), expect=2)
    check("no such file" in msg, msg)
    msg = plot("element", work("lab_demo.h5"), "-o", work("out", "x.png"), expect=2)
    check("kind 'lab'" in msg, msg)
    # A record of the older layout (no layout_version) is refused, naming the file and the fix.
    old = fresh(work("out", "old_layout.h5"))
    with h5py.File(old, "w") as f:
        f.attrs["kind"] = "lab"
        f.attrs["clastic_version"] = "0.0"
        f["series/step"] = np.arange(3, dtype=float)
    msg = plot("lab", old, "-o", work("out", "old.png"), expect=2)
    check(old in msg and "older clastic" in msg and "clastic-upgrade-records" in msg, msg)
    # The default output name is <record stem>_<command>.png in the working directory.
    r = subprocess.run([A.plot, "element", work("element.h5")], cwd=work("out"),
                       capture_output=True, text=True)
    check(r.returncode == 0, r.stderr)
    png(work("out", "element_element.png"))


def test_element_test_flag():
    """`clastic element-test --plot PNG` runs clastic-plot element (found beside clastic)."""
    check(A.clastic, "--clastic needed")
    rec, out = fresh(work("out", "flag.h5")), fresh(work("out", "flag.png"))
    r = subprocess.run([A.clastic, "element-test", "--demo", "-q", "-o", rec, "--plot", out],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"clastic element-test --plot: exit {r.returncode}\n{r.stderr}")
    png(out)


def main():
    global A
    ap = argparse.ArgumentParser()
    ap.add_argument("name")
    ap.add_argument("--plot", required=True, help="the clastic-plot executable")
    ap.add_argument("--package", required=True, help="the folder holding clastic_plot")
    ap.add_argument("--work", required=True)
    ap.add_argument("--clastic")
    ap.add_argument("--data")
    ap.add_argument("--source", help="the source tree (docs/figures)")
    ap.add_argument("--with-fem", action="store_true")
    A = ap.parse_args()
    sys.path.insert(0, A.package)
    if A.name == "make":
        test_records.make(A.work, A.clastic, A.data, A.with_fem)
        return 0
    os.makedirs(work("out"), exist_ok=True)
    try:
        globals()["test_" + A.name]()
    except Failure as exc:
        print(f"FAILED plot.{A.name}: {exc}")
        return 1
    print(f"plot.{A.name}: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
