#!/usr/bin/python3
"""What accuracy costs in time for one DEM laboratory protocol (issue 5 item 5).

Runs `clastic lab` on examples/soil/accuracy_base.yaml (grid sample of 27 grains of 13 balls:
pack to 2 MPa, isotropic loading to 40 MPa, unloading to OCR 2) for a set of settings of
the load/unload ramp `rate`, the local damping `damping` and the time-step factor `dt_safety`,
then compares each run with the reference (the slowest ramp) and draws error against wall time.

    /usr/bin/python3 examples/lab_accuracy_cost.py --clastic build-lab/app/clastic \
        --work /tmp/acc -j 2 -o docs/figures/lab_accuracy_cost.png --table table.md

Quantities (strains from the packed 2 MPa state, natural strains, docs/lab-tests.md):
  eps_v(p) on the loading stage at p = 10, 20, 40 MPa (linear interpolation in p between rows),
  breakage fraction at the end of loading (40 MPa), eps_v at the end of unloading (OCR 2).
Errors: |x - x_ref| / |x_ref| for eps_v at 40 MPa, the largest of those at 10/20/40 MPa, the
breakage at 40 MPa and eps_v after unloading. CPU time is the process's user + system time
(os.wait4), which includes the common pack stage; the load+unload share is estimated in
proportion to steps.
"""
import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np

HERE = Path(__file__).resolve().parent
BASE = HERE / "soil" / "accuracy_base.yaml"
PACK = HERE / "soil" / "accuracy_pack.yaml"  # the pack alone, saved as a sample
FROM_PACK = HERE / "soil" / "accuracy_from_pack.yaml"  # load + unload from that sample

# (label, group, rate [Pa/s] of load and unload, damping, dt_safety); pack stays at 2e11 Pa/s.
DEFAULT = (2.0e11, 0.7, 0.8)
RUNS = [("ref", "rate", 1.25e10, 0.7, 0.8)]
RUNS += [(f"rate {r:.3g}", "rate", r, 0.7, 0.8)
         for r in (2.5e10, 5e10, 1e11, 2e11, 4e11, 8e11, 1.6e12)]
RUNS += [(f"alpha {a}", "damping", 2e11, a, 0.8) for a in (0.3, 0.5, 0.9)]
RUNS += [(f"dt {d}", "dt_safety", 2e11, 0.7, d) for d in (0.2, 0.4, 0.6, 0.9)]
# A 1 % change of the rate changes nothing physical: the spread of these runs against
# "rate 2e11" is the chaotic scatter of this 27-grain sample (breaks are discrete events).
RUNS += [(f"scatter {r:.4g}", "scatter", r, 0.7, 0.8) for r in (1.98e11, 2.02e11)]
# The same two settings from one packed state (accuracy_pack.yaml, default alpha and dt_safety):
# the runs above change the pack too. A run from the saved sample at the defaults is bitwise
# the run in one process (same steps per stage; tests/dem/test_lab.cpp "saved sample").
RUNS += [(f"alpha {a} same pack", "damping, same pack", 2e11, a, 0.8) for a in (0.3, 0.5, 0.9)]
RUNS += [(f"dt {d} same pack", "dt_safety, same pack", 2e11, 0.7, d)
         for d in (0.2, 0.4, 0.6, 0.9)]
PRESSURES = (10e6, 20e6, 40e6)


def make_input(rate, damping, dt, path, packed=None):
    text = (FROM_PACK if packed else BASE).read_text()
    if packed:
        text = text.replace("file: accuracy_packed.h5", f"file: {packed}")
    text = re.sub(r"damping: [0-9.]+", f"damping: {damping}", text)
    text = re.sub(r"dt_safety: [0-9.]+", f"dt_safety: {dt}", text)
    text = re.sub(r"(name: (load|unload),.*rate: )[0-9.e+]+", rf"\g<1>{rate:.6g}", text)
    path.write_text(text)


def launch(exe, yaml, h5):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    log = open(h5.with_suffix(".log"), "w")
    t0 = time.monotonic()
    p = subprocess.Popen([exe, "lab", str(yaml), "-o", str(h5)], stdout=log, stderr=log, env=env)
    return p, t0, log


def run_all(exe, work, jobs):
    work.mkdir(parents=True, exist_ok=True)
    pending = list(enumerate(RUNS))
    running = {}
    timing = {}
    while pending or running:
        while pending and len(running) < jobs:
            i, (label, group, rate, a, d) = pending.pop(0)
            yaml = work / f"run{i:02d}.yaml"
            h5 = work / f"run{i:02d}.h5"
            if h5.exists() and (work / f"run{i:02d}.time").exists():
                timing[i] = tuple(float(x) for x in (work / f"run{i:02d}.time").read_text().split())
                continue
            packed = None
            if "same pack" in group:
                packed = work / "accuracy_packed.h5"
                if not packed.exists():
                    env = dict(os.environ, OMP_NUM_THREADS="1")
                    subprocess.run([exe, "lab", str(PACK), "-o", str(work / "pack.h5"),
                                    "--save-sample", str(packed)], check=True, env=env,
                                   stdout=subprocess.DEVNULL)
            make_input(rate, a, d, yaml, packed)
            p, t0, log = launch(exe, yaml, h5)
            running[p.pid] = (i, p, t0, log)
        if not running:
            continue
        pid, status, ru = os.wait4(-1, 0)
        if pid not in running:
            continue
        i, p, t0, log = running.pop(pid)
        log.close()
        wall = time.monotonic() - t0
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"run {i} ({RUNS[i][0]}) failed: see {work}/run{i:02d}.log")
        timing[i] = (wall, ru.ru_utime + ru.ru_stime)
        (work / f"run{i:02d}.time").write_text(f"{wall} {timing[i][1]}\n")
        print(f"  {RUNS[i][0]}: {wall:.1f} s wall, {timing[i][1]:.1f} s CPU", flush=True)
    return timing


def measures(h5):
    with h5py.File(h5, "r") as f:
        s = {k: f["series"][k][()] for k in ("p", "eps_v", "breakage", "inertial_number", "step",
                                              "e_macro")}
        st = f["stages"]
        names = [n.decode() for n in st["stage_name"][()]]
        first, last = st["first_row"][()].astype(int), st["last_row"][()].astype(int)
        steps, wall = st["steps"][()], st["wall_time"][()]
        reasons = [r.decode() for r in st["stop_reason"][()]]
    il, iu = names.index("load"), names.index("unload")
    assert all(r == "target" for r in reasons), reasons
    # From the saved pack the strains count from it already (natural strains add up).
    ip = names.index("pack") if "pack" in names else None
    e0 = s["eps_v"][last[ip]] if ip is not None else 0.0
    lo = slice(first[il], last[il] + 1)
    p, ev = s["p"][lo], s["eps_v"][lo] - e0
    # p rises along the ramp; rows where it dips (grains breaking) are skipped by taking the
    # first crossing of each pressure.
    out = {}
    for pt in PRESSURES:
        k = int(np.argmax(p >= pt)) if np.any(p >= pt) else len(p) - 1
        if k == 0 or p[k] < pt:
            out[pt] = ev[k]
        else:
            w = (pt - p[k - 1]) / (p[k] - p[k - 1])
            out[pt] = ev[k - 1] + w * (ev[k] - ev[k - 1])
    out["ev40_end"] = ev[-1]  # at the end of the load stage: held at 40 MPa
    out["B40"] = s["breakage"][last[il]]
    out["ev_unload"] = s["eps_v"][last[iu]] - e0
    I = s["inertial_number"][lo]
    ok = (p > 2.5e6) & np.isfinite(I)
    out["I_max"] = np.max(I[ok])  # bursts: grains breaking, walls chasing them
    out["I_med"] = np.median(I[ok])  # the ramp itself
    out["e_pack"] = s["e_macro"][last[ip] if ip is not None else 0]  # the packed state (differs with damping, dt)
    out["steps_lu"] = steps[il] + steps[iu]
    out["steps_all"] = steps.sum()  # what the process ran (from a saved pack: no pack)
    out["wall_lu"] = wall[il] + wall[iu]
    return out


def rel(x, r):
    return abs(x - r) / abs(r)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--clastic", default="build-lab/app/clastic")
    ap.add_argument("--work", default="lab_accuracy_runs", type=Path)
    ap.add_argument("-j", type=int, default=2, help="runs at a time (each on one thread)")
    ap.add_argument("-o", default="lab_accuracy_cost.png")
    ap.add_argument("--table", default=None, help="write the Markdown table here")
    a = ap.parse_args()
    load0 = os.getloadavg()
    timing = run_all(a.clastic, a.work, a.j)
    load1 = os.getloadavg()
    m = [measures(a.work / f"run{i:02d}.h5") for i in range(len(RUNS))]
    ref = m[0]
    rows = []
    hdr = ("| run | rate [Pa/s] | alpha | dt_safety | e packed | I median | I max | steps (load+unload) | wall l+u [s] "
           "| wall total [s] | CPU total [s] | CPU l+u est. [s] | eps_v 40 MPa | err eps_v 40 "
           "| err eps_v max(10,20,40) | B 40 MPa | err B | eps_v OCR 2 | err eps_v OCR 2 |")
    rows.append(hdr)
    rows.append("|" + "---|" * (hdr.count("|") - 1))
    errs = []
    for i, (label, group, rate, al, dt) in enumerate(RUNS):
        x = m[i]
        wall, cpu = timing[i]
        e40 = rel(x[40e6], ref[40e6])
        emax = max(rel(x[pt], ref[pt]) for pt in PRESSURES)
        eB = rel(x["B40"], ref["B40"])
        eu = rel(x["ev_unload"], ref["ev_unload"])
        cpu_lu = cpu * x["steps_lu"] / x["steps_all"]
        errs.append((label, group, x["wall_lu"], cpu_lu, e40, emax, eB, eu))
        rows.append(f"| {label} | {rate:.3g} | {al} | {dt} | {x['e_pack']:.4f} | {x['I_med']:.2g} | {x['I_max']:.2g} | {x['steps_lu']:.0f} "
                    f"| {x['wall_lu']:.1f} | {wall:.1f} | {cpu:.1f} | {cpu_lu:.1f} "
                    f"| {x[40e6]:.4f} | {100 * e40:.2f} % | {100 * emax:.2f} % "
                    f"| {100 * x['B40']:.2f} % | {100 * eB:.1f} % | {x['ev_unload']:.4f} "
                    f"| {100 * eu:.2f} % |")
    table = "\n".join(rows)
    table += (f"\n\nLoad average (1, 5, 15 min) before: {load0[0]:.1f} {load0[1]:.1f} "
              f"{load0[2]:.1f}; after: {load1[0]:.1f} {load1[1]:.1f} {load1[2]:.1f}; "
              f"{a.j} runs at a time, one thread each.\n")
    print(table)
    if a.table:
        Path(a.table).write_text(table)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 3, figsize=(13, 4.2))
    marks = {"rate": "o-", "damping": "s", "dt_safety": "^", "scatter": "x",
             "damping, same pack": "D", "dt_safety, same pack": "v"}
    floor = 1e-5  # the reference itself (error 0) drawn at the floor of the axis
    for ax, k, title in zip(axs, (4, 6, 7), ("eps_v at 40 MPa", "breakage at 40 MPa",
                                              "eps_v after unloading to OCR 2")):
        for g in marks:
            pts = [(e[3], max(e[k], floor), e[0]) for e in errs if e[1] == g and e[0] != "ref"]
            if g == "rate":
                pts.sort()
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], marks[g], label=g)
            for c, y, lab in pts:
                ax.annotate(lab.split()[1] if lab != "ref" else lab, (c, y), fontsize=6, xytext=(2, 2),
                            textcoords="offset points")
        ax.axhline(0.01, color="0.6", lw=0.8, ls="--")
        ax.set_xlabel("CPU time of load + unload [s] (estimated)")
        ax.set_ylabel("relative error against the reference")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axs[0].legend(fontsize=8)
    fig.suptitle("Isotropic 2 -> 40 -> 20 MPa, 27 grains x 13 balls: error vs cost "
                 f"(reference: rate {RUNS[0][2]:.3g} Pa/s)", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.o, dpi=130)
    print("figure:", a.o)


if __name__ == "__main__":
    main()
