#!/usr/bin/python3
"""The study's life cycle as a user meets it (docs/study.md), on tests/study/tiny.yaml:

1. the tiny study end to end (and its HTML report): every stage runs, the record holds the stages, the fit, every
   DEM path beside the fit's element test and the specimen, and the error table, whose numbers
   are recomputed here from the paths it holds;
2. a rerun runs nothing (every stage cached, from the study log);
3. editing only the calibration reruns the calibration and what follows it, no DEM stage;
4. a corrupt cache entry (a flipped byte in the lab record) is rerun with a warning, and the
   rerun gives bitwise the same lab record;
5. kill -9 during the DEM stage, then rerun: the lab stage resumes from its checkpoint and the
   study record's comparison is bitwise that of the uninterrupted study;
6. bad study inputs: exit code 2 and a message naming the study file, the line and the key.

7. a study whose laboratory run is given as a record (no DEM stage: the paper-scale study's
   form) gives the same fit and comparison as the study that ran it;
8. under mpirun -np 2 (when an MPI launcher is given): the same comparison as on one rank.

usage: test_study_cycle.py CLASTIC WORKDIR [MPIEXEC]
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

EXE, WORK = sys.argv[1], sys.argv[2]
MPIEXEC = sys.argv[3] if len(sys.argv) > 3 else ""
HERE = os.path.dirname(os.path.abspath(__file__))
TINY = os.path.join(HERE, "tiny.yaml")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def study(inp, out, expect_rc=0, report=False):
    r = subprocess.run([EXE, "study", inp, "-o", out] + ([] if report else ["--no-report"]),
                       capture_output=True, text=True)
    if r.returncode != expect_rc:
        print(r.stdout, r.stderr)
    check(r.returncode == expect_rc, f"clastic study {os.path.basename(inp)} exits {expect_rc}"
          f" (got {r.returncode})")
    return r


def log_since(out, mark):
    with open(os.path.join(out, "study.log")) as f:
        return f.read()[mark:]


def log_size(out):
    p = os.path.join(out, "study.log")
    return os.path.getsize(p) if os.path.exists(p) else 0


def stage_dir(out, prefix):
    d = [x for x in os.listdir(os.path.join(out, "stages")) if x.startswith(prefix)]
    return os.path.join(out, "stages", sorted(d)[0]) if d else None


def datasets(path, groups):
    out = {}
    with h5py.File(path) as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
        for g in groups:
            f[g].visititems(lambda n, o, g=g: visit(g + "/" + n, o))
    return out


def same(a, b):
    if a.keys() != b.keys():
        return False
    for k in a:
        if k.split("/")[-1] == "wall_time":  # a wall-clock fact, not a result
            continue
        x, y = np.asarray(a[k]), np.asarray(b[k])
        if x.dtype == object or y.dtype == object:  # strings: compare the values
            differ = x.shape != y.shape or list(x.ravel()) != list(y.ravel())
        else:
            differ = x.shape != y.shape or x.dtype != y.dtype or x.tobytes() != y.tobytes()
        if differ:
            print("differs:", k)
            return False
    return True


def glossary_storage():
    """name -> "int64" / "float64" / "string", from `clastic params --glossary-only`."""
    out = subprocess.run([EXE, "params", "--glossary-only"], capture_output=True, text=True).stdout
    table = {}
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 4 and cells[0].startswith("`"):
            table[cells[0].strip("`")] = cells[2]
    return table


BREAK_COLUMNS = {"step", "time", "ball_id", "grain_id", "mode", "position", "normal_force",
                 "shear_force"}


def layout_problems(path, storage):
    """Where a record written by a stage departs from record layout 2 (docs/records.md)."""
    bad = []
    with h5py.File(path) as f:
        if int(f.attrs.get("layout_version", 1)) != 2:
            bad.append("layout_version")
        groups = {}

        def visit(name, obj):
            if not isinstance(obj, h5py.Dataset):
                return
            group, _, leaf = name.rpartition("/")
            want = storage.get(leaf)
            got = {"i": "int64", "f": "float64"}.get(obj.dtype.kind, "string")
            if want is None or want != got:
                bad.append(f"{name}: {got}, glossary {want}")
            if group.rpartition("/")[2] == "breaks":
                groups.setdefault(group, {})[leaf] = obj.shape
        f.visititems(visit)
        for g, cols in groups.items():
            n = cols.get("step", (None,))[0]
            if set(cols) != BREAK_COLUMNS or cols["ball_id"] != (n, 2) or cols["position"] != (n, 3):
                bad.append(f"{g}: {sorted(cols.items())}")
    return bad


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
A = os.path.join(WORK, "a")

# 1. End to end, with the report.
study(TINY, A, report=True)
page = os.path.join(A, "report.html")
html = open(page, encoding="utf-8").read() if os.path.exists(page) else ""
check(html.count("data:image/png;base64,") >= 5 and "isotropic/g" in html,
      "report.html written with its figures embedded")
log = log_since(A, 0)
for s in ("prepare:sample", "lab:isotropic", "calibrate:mcc", "specimen:isotropic-g-mcc"):
    check(re.search(re.escape(s) + r" ran in", log) is not None, f"{s} ran")
rec = os.path.join(A, "study.h5")
# Every record the stages wrote (sample, lab, calibration, fem) and the study's own: integer
# quantities int64, the one /breaks layout (record layout 2, docs/records.md).
storage = glossary_storage()
check(storage.get("step") == "int64" and storage.get("p") == "float64", "glossary storage read")
with h5py.File(rec) as f:
    stage_records = [os.path.join(A, x) for x in f["stages/record"].asstr()[()] if x]
for r in [rec] + stage_records:
    if r.endswith(".h5") and os.path.exists(r):
        bad = layout_problems(r, storage)
        check(not bad, f"{os.path.relpath(r, A)} in record layout 2 {bad[:3]}")
with h5py.File(rec) as f:
    check(f.attrs["kind"] == b"study" or f.attrs["kind"] == "study", "record kind study")
    names = [x.decode() for x in f["stages/stage_name"][()]]
    check(names == ["prepare:sample", "lab:isotropic", "calibrate:mcc",
                    "specimen:isotropic-g-mcc"], f"stages listed in order ({names})")
    check(all(w > 0 for w in f["stages/wall_time"][()]), "every stage's wall time recorded")
    paths = sorted(f["compare/isotropic"].keys())
    check(paths == ["a", "g", "load", "pack", "unload"], f"every DEM path compared ({paths})")
    check("fem_mcc" in f["compare/isotropic/g"], "probe g has the FE specimen")
    fit = f["fits/mcc"]
    est = dict(zip([x.decode() for x in fit["parameter_name"][()]], fit["estimate"][()]))
    check(set(est) == {"lambda", "kappa", "M"} and est["kappa"] < est["lambda"],
          f"fitted parameters recorded ({est})")
    # The calibration record's estimate is the study record's.
    crec = os.path.join(A, f["stages/record"][2].decode())
    with h5py.File(crec) as c:
        check(np.array_equal(c["fit/estimate"][()], fit["estimate"][()]),
              "fit estimate equals the calibration record's")
    # The error table recomputed from the paths it compares.
    e = f["errors"]
    rows = list(zip([x.decode() for x in e["path"][()]], [x.decode() for x in e["model"][()]],
                    [x.decode() for x in e["quantity"][()]], e["rms"][()], e["max_abs"][()]))
    check(len(rows) > 0, "error table written")
    worst = 0.0
    for path, model, q, rms, mx in rows:
        o = f[f"compare/isotropic/{path}/observed/{q}"][1:]
        m = f[f"compare/isotropic/{path}/{model}/{q}"][1:]
        ok = np.isfinite(o) & np.isfinite(m)
        d = m[ok] - o[ok]
        ref_rms, ref_max = np.sqrt(np.mean(d * d)), np.max(np.abs(d))
        scale = max(ref_max, 1e-300)
        worst = max(worst, abs(rms - ref_rms) / scale, abs(mx - ref_max) / scale)
    check(worst < 1e-12, f"error table = recomputed RMS and max (worst relative {worst:.2e})")
    # The specimen's p along probe g (constant p) stays at the probe's start p.
    pg = f["compare/isotropic/g/fem_mcc/p"][()]
    p0 = f["compare/isotropic/g/observed/p"][0]
    good = pg[np.isfinite(pg)]
    check(len(good) > 2 and np.max(np.abs(good - p0)) < 1e-6 * p0,
          f"specimen holds p on probe g (max |p - p0| {np.max(np.abs(good - p0)):.3g} Pa)")
reference = datasets(rec, ["compare", "errors", "fits"])

# 2. A rerun runs nothing.
mark = log_size(A)
study(TINY, A)
log = log_since(A, mark)
check(" ran in " not in log and log.count(" cached ") == 4, "rerun: every stage cached")

# 3. Only the calibration edited: no DEM stage runs.
edited = os.path.join(WORK, "edited.yaml")
with open(TINY) as f:
    text = f.read()
with open(edited, "w") as f:
    f.write(text.replace("starts: 2, seed: 1", "starts: 3, seed: 1"))
mark = log_size(A)
study(edited, A)
log = log_since(A, mark)
check("prepare:sample cached" in log and "lab:isotropic cached" in log,
      "calibration edited: prepare and lab cached")
check("calibrate:mcc ran in" in log and "specimen:isotropic-g-mcc ran in" in log,
      "calibration edited: the calibration and the specimen after it ran")

# 3b. --prune keeps only the stages of the study as it stands (the edited calibration's go).
check(len(os.listdir(os.path.join(A, "stages"))) == 6, "two keys of the calibration kept")
r = subprocess.run([EXE, "study", TINY, "-o", A, "--no-report", "--prune"], capture_output=True,
                   text=True)
with h5py.File(os.path.join(A, "study.h5")) as f:
    own = sorted(os.path.basename(x) for x in f["stages/folder"].asstr()[()])
check(r.returncode == 0 and sorted(os.listdir(os.path.join(A, "stages"))) == own,
      "--prune: the stage folders are the study's own")

# 4. A corrupt cache entry is rerun with a warning, to the same record.
lab = os.path.join(stage_dir(A, "lab-isotropic"), "lab.h5")
with h5py.File(lab) as f:
    lab_groups = [k for k in f.keys() if isinstance(f[k], h5py.Group)]
lab_reference = datasets(lab, lab_groups)
good = open(lab, "rb").read()
bad = bytearray(good)
bad[len(bad) // 2] ^= 0xFF
open(lab, "wb").write(bytes(bad))
mark = log_size(A)
r = study(TINY, A)
log = log_since(A, mark)
check("corrupt: lab.h5 fails its checksum" in log and "warning" in r.stderr,
      "corrupt lab record: warned")
check("lab:isotropic ran in" in log, "corrupt lab record: lab stage rerun")
check(same(datasets(lab, lab_groups), lab_reference), "the rerun lab record: bitwise the same data")
check(same(datasets(os.path.join(A, "study.h5"), ["compare", "errors", "fits"]), reference),
      "after the rerun of the corrupt entry: the same comparison")

# 5. kill -9 during the DEM stage, then rerun.
B = os.path.join(WORK, "b")
proc = subprocess.Popen([EXE, "study", TINY, "-o", B, "--no-report", "-q"],
                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
killed = False
t0 = time.time()
while time.time() - t0 < 120 and proc.poll() is None:
    d = stage_dir(B, "lab-isotropic") if os.path.isdir(os.path.join(B, "stages")) else None
    if d and any(x.startswith("lab.ckpt") and ".part" not in x for x in os.listdir(d)) \
            and not os.path.exists(os.path.join(d, "stage.done")):
        proc.send_signal(signal.SIGKILL)
        killed = True
        break
    time.sleep(0.02)
proc.wait()
check(killed, "killed the study while its lab stage ran, after a checkpoint")
time.sleep(0.5)  # the stage process dies with the study (PR_SET_PDEATHSIG)
mark = log_size(B)
study(TINY, B)
log = log_since(B, mark)
check("lab:isotropic resumes" in log, "rerun after kill -9: the lab stage resumes")
check(same(datasets(os.path.join(B, "study.h5"), ["compare", "errors", "fits"]), reference),
      "rerun after kill -9: bitwise the comparison of the uninterrupted study")

# 6. Bad study inputs: file:line, key, exit 2.
def bad_input(name, old, new, expect):
    p = os.path.join(WORK, name)
    with open(p, "w") as f:
        f.write(text.replace(old, new))
    r = study(p, A, expect_rc=2)
    check(re.search(expect, r.stderr) is not None, f"{name}: message matches {expect!r}")
    if re.search(expect, r.stderr) is None:
        print(r.stderr)


line_of = lambda s: text[:text.index(s)].count("\n") + 1
bad_input("bad_run.yaml", "{run: isotropic,", "{run: isotropc,",
          rf"bad_run.yaml:{line_of('{run: isotropic,')}.*isotropc.*no such laboratory run.*isotropic")
bad_input("bad_prepare.yaml", "n_grains: 8", "n_grains: -8",
          rf"bad_prepare.yaml:{line_of('n_grains: 8')}.*sample.prepare.sample.n_grains")
bad_input("bad_lab.yaml", "pressure: 6.0e+6", "pressure: -6.0e+6",
          rf"bad_lab.yaml:{line_of('pressure: 6.0e+6')}.*lab.isotropic.stages")
bad_input("bad_flow.yaml", "  isotropic:\n    lab: {measure_every: 20, servo_v_max: 1.0}\n",
          "  isotropic: {lab: {measure_every: 20}}\n  other:\n    lab: {measure_every: 20}\n",
          r"bad_flow.yaml:\d+.*block mapping")
# The specimen's load increments were `steps` (the glossary's DEM time steps): the old key names
# the new one.
bad_input("bad_steps.yaml", "increments: 20}", "steps: 20}",
          rf"bad_steps.yaml:{line_of('increments: 20}')}: comparison.specimen.steps: this key was "
          r"renamed to comparison.specimen.increments")

# 7. The laboratory run given as a record: no sample, no DEM stage, the same comparison.
sections = re.split(r"(?m)^(?=[a-z_]+:)", text)
kept = [x for x in sections if x.startswith(("calibration:", "comparison:"))]
given = os.path.join(WORK, "given.yaml")
with open(given, "w") as f:
    f.write(f"lab:\n  isotropic:\n    record: {lab}\n" + "".join(kept))
D = os.path.join(WORK, "d")
study(given, D)
log = log_since(D, 0)
check("prepare:" not in log and "lab:" not in log, "record run: no DEM stage")
with h5py.File(os.path.join(D, "study.h5")) as f:
    check([x.decode() for x in f["runs/record"][()]] == [lab], "record run listed under /runs")
check(same(datasets(os.path.join(D, "study.h5"), ["compare", "errors", "fits"]), reference),
      "record run: bitwise the fit and comparison of the study that ran it")

# 8. Two ranks: the stages of each wave shared among them, the same study record.
if MPIEXEC:
    C = os.path.join(WORK, "c")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    r = subprocess.run([MPIEXEC, "--oversubscribe", "-np", "2", EXE, "study", TINY, "-o", C,
                        "--no-report"], capture_output=True, text=True, env=env)
    check(r.returncode == 0, f"mpirun -np 2 clastic study exits 0 (got {r.returncode})")
    if r.returncode:
        print(r.stdout, r.stderr)
    check("2 ranks" in r.stderr, "the study ran on 2 ranks")
    check(same(datasets(os.path.join(C, "study.h5"), ["compare", "errors", "fits"]), reference),
          "two ranks: bitwise the comparison of one rank")
else:
    print("NOTE: no MPI launcher given: the two-rank part is not run")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
