#!/usr/bin/python3
"""Platen-speed convergence of `clastic crush`, grain by grain (docs/grains.md, "Platen speed").

Crushes the same N grains (same seeds, so the same orientations and bonds) at each speed given,
then compares each speed with the next slower one: the relative change of every grain's peak
force, (F(v/2) - F(v)) / F(v/2), its maximum and median over the grains, how many grains move
by more than 1 %, and the change of the population's mean and median peak force. The issue's
criterion is a speed at which halving it changes the peak force by under 1 %; the population's
Weibull modulus and scale (maximum likelihood, with the 95 % interval of the scale) are printed
per speed as well, with the change of the scale against the speed before.

Usage: /usr/bin/python3 examples/crush_speed_study.py CLASTIC INPUT.yaml [--speeds 0.05,0.025]
       [-n 16] [-t 2] [--out DIR] [--extra ARG ...]
A record that exists already (DIR/speed_<v>.h5) is read, not run again.
"""
import argparse
import os
import subprocess

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("clastic")
    ap.add_argument("input")
    ap.add_argument("--speeds", default="0.05,0.025,0.0125,0.00625")
    ap.add_argument("-n", type=int, default=16)
    ap.add_argument("-t", type=int, default=2)
    ap.add_argument("--out", default="speed_study")
    args = ap.parse_args()
    speeds = [float(s) for s in args.speeds.split(",")]
    os.makedirs(args.out, exist_ok=True)
    runs = []
    for v in speeds:
        path = os.path.join(args.out, f"speed_{v:g}.h5")
        if not os.path.exists(path):
            subprocess.run([args.clastic, "crush", args.input, "-n", str(args.n), "-t", str(args.t),
                            "--platen-speed", f"{v:.17g}", "-o", path, "-q"], check=True)
        with h5py.File(path, "r") as f:
            assert abs(f.attrs["platen_speed"] - v) <= 1e-12 * v, path
            runs.append({"v": v, "F": f["grains/peak_force"][()],
                         "failed": f["grains/failed"][()],
                         "m_rank": float(f["weibull/rank/weibull_modulus"][0]),
                         "m_ml": float(f["weibull/mle/weibull_modulus"][0]),
                         "s0_ml": float(f["weibull/mle/weibull_scale"][0]),
                         "s0_ci": f["weibull/mle/weibull_scale_ci"][()],
                         "sec": float(f.attrs["run_seconds"]), "n": len(f["grains/peak_force"])})
    print(f"{args.n} grains of {args.input}; wall time on {args.t} thread(s)")
    print("| speed [m/s] | wall per grain [s] | mean F [N] | median F [N] | vs the speed before: "
          "max abs change | median abs change | grains > 1 % | mean F change |")
    print("|---|---|---|---|---|---|---|---|")
    for k, r in enumerate(runs):
        F = r["F"]
        cells = [f"{r['v']:g}", f"{r['sec'] / r['n']:.2f}", f"{F.mean():.4g}",
                 f"{np.median(F):.4g}"]
        if k == 0:
            cells += ["", "", "", ""]
        else:
            prev = runs[k - 1]["F"]
            ch = (F - prev) / F
            worst = np.argsort(-np.abs(ch))[:3]
            cells += [f"{100 * np.abs(ch).max():.2f} % (grains {', '.join(map(str, worst))})",
                      f"{100 * np.median(np.abs(ch)):.2f} %",
                      f"{int((np.abs(ch) > 0.01).sum())} of {len(F)}",
                      f"{100 * (F.mean() - prev.mean()) / F.mean():+.2f} %"]
        print("| " + " | ".join(cells) + " |")
    # The population's statistics, what the Weibull analysis (and the soil) uses: the criterion
    # read for the population.
    print("\n| speed [m/s] | rank m | ML m | ML sigma0 [MPa] (95 %) | sigma0 change vs the speed before |")
    print("|---|---|---|---|---|")
    for k, r in enumerate(runs):
        ch = "" if k == 0 else f"{100 * (r['s0_ml'] - runs[k - 1]['s0_ml']) / r['s0_ml']:+.2f} %"
        print(f"| {r['v']:g} | {r['m_rank']:.3f} | {r['m_ml']:.3f} | {r['s0_ml'] * 1e-6:.2f} "
              f"[{r['s0_ci'][0] * 1e-6:.2f}, {r['s0_ci'][1] * 1e-6:.2f}] | {ch} |")
    # Every grain's force at every speed, for the record.
    print("\npeak force [N] per grain:")
    print("grain " + " ".join(f"{r['v']:>10g}" for r in runs))
    for i in range(args.n):
        print(f"{i:>5} " + " ".join(f"{r['F'][i]:>10.5g}" for r in runs))


if __name__ == "__main__":
    main()
