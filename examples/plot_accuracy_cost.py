#!/usr/bin/env python3
"""Error against time per path of the MCC integrators, from `clastic bench constitutive --csv`.

One panel per path (undrained, drained triaxial): the implicit return at 1 ... 10,000
increments, the explicit integrator at each STOL across increment counts (one line per STOL)
and its STOL sweep at a fixed count. Log-log; the lower-left envelope is the cheaper road to a
given accuracy (docs/accuracy-cost.md).

    /usr/bin/python3 examples/plot_accuracy_cost.py accuracy_cost.csv -o docs/figures/accuracy_cost.png
"""
import argparse
import csv
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:
    sys.stderr.write(f"plot_accuracy_cost.py: {exc.name or exc} is missing (apt-get install python3-matplotlib)\n")
    sys.exit(3)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", help="CSV of clastic bench constitutive --csv")
    ap.add_argument("-o", "--output", default="accuracy_cost.png")
    ap.add_argument("--title", default="", help="e.g. the machine the bench ran on")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    for r in rows:
        for k in ("steps", "evaluations"):
            r[k] = int(r[k])
        for k in ("stol", "error", "us_per_path", "ns_per_update"):
            r[k] = float(r[k])

    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
    for ax, path in zip(axes, ("undrained", "drained")):
        rs = [r for r in rows if r["path"] == path and r["error"] == r["error"]]  # drop NaN
        imp = sorted((r for r in rs if r["integrator"] == "implicit"), key=lambda r: r["steps"])
        ax.plot([r["us_per_path"] for r in imp], [r["error"] for r in imp], "o-", color="k", lw=2,
                label="implicit (1 ... 10,000 increments)")
        for r in imp:
            ax.annotate(str(r["steps"]), (r["us_per_path"], r["error"]), textcoords="offset points",
                        xytext=(4, 4), fontsize=7)
        exp = [r for r in rs if r["integrator"] == "explicit"]
        counts = sorted({r["steps"] for r in exp})
        stols = sorted({r["stol"] for r in exp})
        # STOL sweep at the count that has every STOL.
        sweep_n = max(counts, key=lambda n: sum(1 for r in exp if r["steps"] == n))
        sweep = sorted((r for r in exp if r["steps"] == sweep_n), key=lambda r: -r["stol"])
        ax.plot([r["us_per_path"] for r in sweep], [r["error"] for r in sweep], "s--",
                color="tab:blue", label=f"explicit, {sweep_n} increment(s), STOL 1e-2 ... 1e-10")
        for r in sweep:
            ax.annotate(f"{r['stol']:.0e}", (r["us_per_path"], r["error"]), textcoords="offset points",
                        xytext=(4, -9), fontsize=6, color="tab:blue")
        colours = {1e-3: "tab:orange", 1e-6: "tab:green", 1e-9: "tab:red"}
        for stol, col in colours.items():
            line = sorted((r for r in exp if r["stol"] == stol), key=lambda r: r["steps"])
            if len(line) < 2:
                continue
            ax.plot([r["us_per_path"] for r in line], [r["error"] for r in line], "^-", color=col,
                    lw=1, label=f"explicit, STOL {stol:.0e}, 1 ... 10,000 increments")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("time per path [us] (element-test driver, one core)")
        ax.set_ylabel("relative error against the closed form")
        ax.set_title(f"{path} triaxial compression")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=7, loc="lower left")
    fig.suptitle("What accuracy costs at the MCC material point" + (f" ({a.title})" if a.title else ""))
    fig.tight_layout()
    fig.savefig(a.output, dpi=130)
    print(a.output)


if __name__ == "__main__":
    main()
