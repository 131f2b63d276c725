#!/usr/bin/python3
"""What the preparation's drag on grains in flight saves, and what it changes (issue 17 lever).

In a loose e0 box (initial_stress 0, the seed paper's setting) the strong-bond stage of
`clastic prepare` cycles until the grains, which no contact slows, have drifted to rest; the
background drag `sample.relax_drag` (System::set_drag, docs/soil-samples.md "Grains in
flight") slows them. For each seed and drag rate this script prepares a sample of HCP-57 grains
(the paper's grain, flaw bonds at 2.1 N, e0 = 0.5), then runs on it the paper's isotropic test
(load to 40 MPa, unload to OCR 2) and its 1D test (oedometer to 35.7 % at 100 /s), and prints
one markdown table: steps and CPU of the preparation's strong-bond stage, the state it leaves,
and the numbers of docs/soil-paper.md's table (isotropic breakage and e at the end of the load
stage, held at 40 MPa; 1D onset,
K0 early and plateau, breakage at the end, the median sigma_v of the plateau's rows) beside their CPU. The seeds at drag 0
give the run-to-run scatter of today's protocol at this scale.

    /usr/bin/python3 examples/prepare_drag_study.py --clastic build/app/clastic \
        --work /tmp/drag_study --grains 30 --seeds 1 2 3 --drags 0 1e5 -j 2

Every job runs on one OpenMP thread, `-j` at a time; CPU seconds are the process's user +
system time (os.wait4). Runs whose record exists are not rerun (delete --work to start over).
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import paper_soil  # noqa: E402  (the numbers of docs/soil-paper.md's table)

BONDS = "bond_strength: {scheme: flaws, normal_strength: 2.1, shear_strength: 2.1}\n"


def prepare_input(grains, seed, drag):
    return ("grain: {lattice: hcp, ball_diameter: 1.0e-4, seed: %d}\n" % seed + BONDS +
            "sample: {n_grains: %d, e0: 0.5, initial_stress: 0, relax_drag: %g}\n" % (grains, drag))


def isotropic_input(sample):
    return (f"sample: {{file: {sample}}}\n" + BONDS + "lab: {measure_every: 200}\nstages:\n"
            "  - {type: isotropic, name: load, pressure: 4.0e+7, rate: 2.0e+11, unbalanced: 1.0e-2}\n"
            "  - {type: isotropic, name: unload, ocr: 2, rate: 2.0e+11, unbalanced: 1.0e-2}\n")


def oedometer_input(sample):
    return (f"sample: {{file: {sample}}}\n" + BONDS + "lab: {measure_every: 200}\nstages:\n"
            "  - {type: oedometer, name: 1d, strain_rate: 100, stop: {axial_strain: 0.357}}\n")


class Jobs:
    """At most `n` processes at a time; each one's CPU seconds from os.wait4."""

    def __init__(self, n):
        self.n, self.running, self.cpu = n, {}, {}

    def wait_one(self):
        pid, status, usage = os.wait4(-1, 0)
        name = self.running.pop(pid)
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"{name}: failed (exit {os.waitstatus_to_exitcode(status)})")
        self.cpu[name] = usage.ru_utime + usage.ru_stime

    def start(self, name, argv):
        while len(self.running) >= self.n:
            self.wait_one()
        env = dict(os.environ, OMP_NUM_THREADS="1")
        self.running[subprocess.Popen(argv, env=env).pid] = name

    def wait_all(self):
        while self.running:
            self.wait_one()


def end_of_load(path):
    """e and breakage at the end of the isotropic load stage (held at 40 MPa to its target)."""
    s, st, _ = paper_soil.read(path)
    r = int(st["last_row"][st["stage_name"].index("load")])
    return {"e": float(s["e_macro"][r]), "b": float(s["breakage"][r]), "p": float(s["p"][r])}


def strong_stage(path):
    with h5py.File(path, "r") as f:
        st, sm = f["stages"], f["summary"]
        return {"steps": int(st["steps"][2]), "grain_contacts": int(sm["n_grain_contacts"][0]),
                "wall_contacts": int(sm["n_wall_contacts"][0])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--clastic", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--grains", type=int, default=30)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--drags", type=float, nargs="+", default=[0.0, 1e5])
    ap.add_argument("-j", type=int, default=2)
    a = ap.parse_args()
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    cases = [(s, g) for g in a.drags for s in a.seeds]  # interleaved: seeds within each drag
    name = {c: f"s{c[0]}_drag{c[1]:g}" for c in cases}
    jobs = Jobs(a.j)
    t0 = time.time()
    for c in cases:
        n = name[c]
        if not (work / f"prep_{n}.h5").exists():
            (work / f"prep_{n}.yaml").write_text(prepare_input(a.grains, *c))
            jobs.start(f"prep_{n}", [a.clastic, "prepare", str(work / f"prep_{n}.yaml"), "-o",
                                     str(work / f"{n}.sample"), "-r", str(work / f"prep_{n}.h5"), "-q"])
    jobs.wait_all()
    for c in cases:
        n = name[c]
        for kind, make in (("iso", isotropic_input), ("oed", oedometer_input)):
            if not (work / f"{kind}_{n}.h5").exists():
                (work / f"{kind}_{n}.yaml").write_text(make(work / f"{n}.sample"))
                jobs.start(f"{kind}_{n}", [a.clastic, "lab", str(work / f"{kind}_{n}.yaml"), "-o",
                                           str(work / f"{kind}_{n}.h5"), "-q", "-t", "1"])
    jobs.wait_all()
    # CPU seconds of every job ever run here, kept beside the records (a table redrawn from
    # existing records keeps them).
    cpu_file = work / "cpu.json"
    cpu_all = json.loads(cpu_file.read_text()) if cpu_file.exists() else {}
    cpu_all.update(jobs.cpu)
    cpu_file.write_text(json.dumps(cpu_all, indent=1))
    print(f"{a.grains} HCP-57 grains, e0 = 0.5, initial_stress 0; {time.time() - t0:.0f} s wall "
          f"for the jobs run now ({len(jobs.cpu)}), {a.j} at a time, one thread each\n")
    cpu = lambda k: f"{cpu_all[k]:.1f}" if k in cpu_all else "?"  # noqa: E731
    print("| seed | relax_drag [1/s] | strong-bond steps | prepare CPU [s] | grain / wall "
          "contacts | iso: B at 40 MPa | iso: e at 40 MPa | iso CPU [s] | 1D onset | "
          "1D K0 early | 1D K0 plateau | 1D B end | 1D sigma_v, last fifth [MPa] | 1D CPU [s] |")
    print("|" + "---|" * 14)
    for c in cases:
        n = name[c]
        p = strong_stage(work / f"prep_{n}.h5")
        i = end_of_load(str(work / f"iso_{n}.h5"))
        o = paper_soil.oedometer_numbers(str(work / f"oed_{n}.h5"))
        # sigma_v jumps by tens of MPa from row to row near the end (grains crushing): the
        # median over the rows of the K0 plateau (the last fifth of the strain) stands for it.
        ea, sv = o["series"][0], o["series"][1]
        sv_late = float(np.median(sv[ea >= ea[0] + 0.8 * (ea[-1] - ea[0])]))
        print(f"| {c[0]} | {c[1]:g} | {p['steps']} | {cpu('prep_' + n)} | "
              f"{p['grain_contacts']} / {p['wall_contacts']} | {i['b']:.4f} | "
              f"{i['e']:.4f} | {cpu('iso_' + n)} | {100 * o['onset']:.1f} % | "
              f"{o['k0_early']:.2f} | {o['k0_late']:.2f} | {o['b_end']:.4f} | "
              f"{sv_late * 1e-6:.1f} | {cpu('oed_' + n)} |")


if __name__ == "__main__":
    main()
