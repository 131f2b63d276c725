#!/usr/bin/python3
"""Run the seed paper's soil tests at full scale and make the results page's figures and table
(docs/soil-paper.md).

    /usr/bin/python3 examples/soil/paper/run_paper.py --clastic build/app/clastic \
        [--work paper-runs] [-j 2] [--only prep,1d,iso,fan] [--dry-run]

Jobs (inputs beside this script, run with the work folder as working directory, so that the
prepared sample files are found there):
  prepare_159, prepare_389                           (the two packings)
  oedometer_159_flaws, oedometer_159_unbreakable     (1D on the 159-grain packing)
  isotropic_389_identical, isotropic_389_flaws       (Test 1 and Test 3 on the 389-grain packing)
  fan_389_flaws                                      (Test 3 and probes a..h; the probes on two threads)
  fan_389_h_slow                                     (Test 3 and path h alone at a tenth of the rate)
Each laboratory input redraws the bond strengths on its packing (bond_strength beside
sample.file), so the crushable and unbreakable 1D tests, and Tests 1 and 3, share their grains.
Up to -j jobs run at once (a fan's probes add a thread). A job whose record exists is not rerun; a
job whose checkpoint (<record>.ckpt) exists is resumed (`clastic lab --resume`), so the script
can be stopped and started again at any time. Each job runs with OMP_NUM_THREADS=1: the engine's
loops serial, a fan's probes spread over its -t threads (one probe each), so that jobs sharing
the cores never spin at each other's OpenMP barriers. A running job has <work>/<job>.pid: a
second runner on the same folder (after the first was stopped while its jobs went on) waits for
a job whose pid is alive instead of starting it again, and counts its cores as busy. Each job's
wall and CPU time (os.wait4) goes to <work>/timings.json; the logs to <work>/<job>.log. At the
end examples/paper_soil.py writes the figures and <work>/table.md from whatever records exist.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.dirname(os.path.dirname(HERE))

JOBS = [
    # name, command kind, depends on, cores counted against -j, threads (-t). In this order of
    # priority: the fan is the longest job (Test 3, then eight probes), so it starts first; its
    # stages run on one thread and only its probes on two, so it counts as one core (while its
    # probes run, the cores are shared by one thread more than -j: no thread spins, the work
    # is the same).
    ("prepare_159", "prepare", [], 1, 1),
    ("prepare_389", "prepare", [], 1, 1),
    ("oedometer_159_flaws", "lab", ["prepare_159"], 1, 1),
    ("fan_389_flaws", "lab", ["prepare_389"], 1, 2),
    ("isotropic_389_identical", "lab", ["prepare_389"], 1, 1),
    # Test 3 alone (the fan's first two stages, bitwise): its numbers long before the probes end.
    ("isotropic_389_flaws", "lab", ["prepare_389"], 1, 1),
    ("oedometer_159_unbreakable", "lab", ["prepare_159"], 1, 1),
    # Path h again at a tenth of the fan's stress rate (the fan's h left its line: rate check).
    ("fan_389_h_slow", "lab", ["prepare_389"], 1, 1),
]
GROUPS = {"prep": "prepare_", "1d": "oedometer_", "iso": "isotropic_", "fan": "fan_"}


def output_of(name, kind):
    return name + (".sample" if kind == "prepare" else ".h5")


def command(clastic, name, kind, threads):
    inp = name + ".yaml"
    if kind == "prepare":
        return [clastic, "prepare", inp, "-o", name + ".sample", "-r", name + ".h5", "-t",
                str(threads)]
    cmd = [clastic, "lab", inp, "-o", name + ".h5", "-t", str(threads)]
    if os.path.exists(name + ".h5.ckpt"):
        cmd += ["--resume", name + ".h5.ckpt"]
    return cmd


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def foreign_pid(name):
    """The pid of `name` started by another runner and still running, else None."""
    try:
        pid = int(open(name + ".pid").read().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    return pid if pid != os.getpid() and alive(pid) else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--clastic", required=True)
    ap.add_argument("--work", default="paper-runs")
    ap.add_argument("-j", type=int, default=2, help="cores to keep busy")
    ap.add_argument("--only", default="prep,1d,iso,fan")
    ap.add_argument("--dry-run", action="store_true")
    a = ap.parse_args()
    clastic = os.path.abspath(a.clastic)
    os.makedirs(a.work, exist_ok=True)
    os.chdir(a.work)
    prefixes = [GROUPS[g] for g in a.only.split(",")]
    for name, *_ in JOBS:
        shutil.copyfile(os.path.join(HERE, name + ".yaml"), name + ".yaml")
    timings = json.load(open("timings.json")) if os.path.exists("timings.json") else {}

    todo = [j for j in JOBS if any(j[0].startswith(p) for p in prefixes)
            and not os.path.exists(output_of(j[0], j[1]))]
    running = {}  # pid -> (name, cores, t0, log)
    planned = set()  # --dry-run: the jobs it would have started (their outputs count as made)
    foreign = {}  # jobs of another runner still running: name -> (pid, cores)
    for job in list(todo):
        pid = foreign_pid(job[0])
        if pid is not None:
            foreign[job[0]] = (pid, min(job[3], a.j))
            todo.remove(job)
            print(f"{job[0]}: running already (pid {pid}); waiting for it", flush=True)
    free = a.j - sum(c for _, c in foreign.values())
    while todo or running or foreign:
        for name, (pid, cores) in list(foreign.items()):
            if not alive(pid):
                del foreign[name]
                free += cores
                print(time.strftime("%H:%M:%S"), f"{name}: the other runner's job ended", flush=True)
        started = False
        for job in list(todo):
            name, kind, deps, cores, threads = job
            if any(not os.path.exists(output_of(d, "prepare")) and d not in planned
                   for d in deps):
                if not any(d in [j[0] for j in todo] or d in [r[0] for r in running.values()]
                           or d in foreign for d in deps):
                    print(f"{name}: its sample is missing and not scheduled; skipped")
                    todo.remove(job)
                continue
            need = min(cores, a.j)
            if need > free:
                continue
            cmd = command(clastic, name, kind, threads)
            print(time.strftime("%H:%M:%S"), "start", " ".join(cmd), flush=True)
            todo.remove(job)
            if a.dry_run:
                planned.add(name)
                continue
            log = open(name + ".log", "a")
            env = dict(os.environ, OMP_NUM_THREADS="1")
            p = subprocess.Popen(cmd + ["-q"], stdout=log, stderr=subprocess.STDOUT, env=env)
            with open(name + ".pid", "w") as f:
                f.write(f"{p.pid}\n")
            running[p.pid] = (name, need, time.time(), log)
            free -= need
            started = True
        if a.dry_run:
            if not started:
                break
            continue
        if not running:
            if foreign:
                time.sleep(10)
                continue
            if todo and not started:
                print("nothing can start:", [j[0] for j in todo])
                break
            continue
        # Block for our own children, but look at the other runner's jobs every 10 s.
        pid, status, usage = os.wait4(-1, os.WNOHANG if foreign else 0)
        if pid == 0:
            time.sleep(10)
            continue
        name, need, t0, log = running.pop(pid)
        log.close()
        if os.path.exists(name + ".pid"):
            os.remove(name + ".pid")
        free += need
        rc = os.waitstatus_to_exitcode(status)
        prev = timings.get(name, {"wall": 0.0, "cpu": 0.0, "runs": 0})
        timings[name] = {**prev, "wall": prev["wall"] + time.time() - t0,
                         "cpu": prev["cpu"] + usage.ru_utime + usage.ru_stime,
                         "runs": prev["runs"] + 1, "rc": rc, "cores": need}
        with open("timings.json.tmp", "w") as f:
            json.dump(timings, f, indent=1)
        os.replace("timings.json.tmp", "timings.json")
        print(time.strftime("%H:%M:%S"), f"{name}: exit {rc}, wall {timings[name]['wall']:.0f} s, "
              f"CPU {timings[name]['cpu']:.0f} s", flush=True)

    args = [sys.executable, os.path.join(EXAMPLES, "paper_soil.py"), "-o", "figures",
            "--table", "table.md"]
    for flag, rec in (("--oed-crush", "oedometer_159_flaws.h5"),
                      ("--oed-unbreak", "oedometer_159_unbreakable.h5"),
                      ("--iso1", "isotropic_389_identical.h5"),
                      ("--iso3", "isotropic_389_flaws.h5" if os.path.exists("isotropic_389_flaws.h5")
                       else "fan_389_flaws.h5"),
                      ("--fan", "fan_389_flaws.h5"),
                      ("--h-slow", "fan_389_h_slow.h5")):
        if os.path.exists(rec):
            args += [flag, rec]
    if len(args) > 6 and not a.dry_run:
        subprocess.run(args, check=True)


if __name__ == "__main__":
    main()
