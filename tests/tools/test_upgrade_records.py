#!/usr/bin/python3
"""tools/upgrade_records.py: layout-1 records of each kind (written here with h5py as clastic
wrote them before layout_version) come out in layout 2 (docs/records.md) with every value the
same; the records committed as reference data are layout 2 already.

    test_upgrade_records.py --source SOURCE_DIR --work DIR
"""
import argparse
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

A = None


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def upgrade(*args):
    script = os.path.join(A.source, "tools", "upgrade_records.py")
    return subprocess.run(["/usr/bin/python3", script, *args], capture_output=True, text=True)


def layout_1(path):
    """One record with every layout-1 form: lab-like series and stages, a dem /breaks group,
    sample bonds and seed, a crush /breaks group without ball pairs, probe attributes."""
    with h5py.File(path, "w") as f:
        f.attrs["kind"] = "lab"
        f.attrs["clastic_version"] = "0.1.0"
        f.attrs["n_balls"] = 351.0
        f.attrs["sample_seed"] = 7.0
        f.attrs["seed"] = "12"
        f.attrs["grain_diameter"] = 3e-4
        f.create_group("parameters").attrs["sample.seed"] = "7"
        f["series/step"] = np.array([0.0, 20.0, 40.0])
        f["series/p"] = np.array([1.0e5, 1.5e5, np.pi])
        f["series/stage"] = np.array([0.0, 0.0, 1.0])
        f["stages/first_row"] = np.array([0.0, 2.0])
        f["stages/steps"] = np.array([20.0, 20.0])
        f.create_group("probes/a").attrs["steps"] = 12420.0
        b = f.create_group("breaks")
        b["step"] = np.array([5.0, 9.0])
        b["time"] = np.array([1e-6, 2e-6])
        b["ball_id"] = np.array([0, 1, 3, 4], dtype=np.int64)
        b["grain_id"] = np.array([0, 1], dtype=np.int64)
        b["mode"] = np.array([0, 1], dtype=np.int64)
        b["position"] = np.zeros((2, 3))
        b["force"] = np.array([[-0.01, 0.002], [0.5, np.e]])
        b["force"].attrs["unit"] = "N"
        b.attrs["ball_id_shape"] = "n x 2 (ball i, ball j), row-major"
        b.attrs["force_columns"] = "normal force (compression positive), shear force"
        b.attrs["mode_codes"] = "0 tensile, 1 shear"
        c = f.create_group("crush/breaks")
        c["step"] = np.array([3], dtype=np.int64)
        c["normal_force"] = np.array([1.25])
        f["final/bonds/ball_id"] = np.array([0, 1, 1, 2, 2, 3], dtype=np.int64)
        f["final/bonds/bond_alive"] = np.array([1.0, 0.0, 1.0])
        f["final/bonds/normal_strength"] = np.array([1.0, 2.0, 3.0])
        f.create_dataset("study/stages/status", data=["ran", "kept"], dtype=h5py.string_dtype())


def test_converts_each_form():
    old = os.path.join(A.work, "old.h5")
    new = os.path.join(A.work, "new.h5")
    layout_1(old)
    r = upgrade(old, "-o", new)
    check(r.returncode == 0, r.stderr)
    check("ball pairs" in r.stderr, "the crush breaks without ball pairs are named: " + r.stderr)
    with h5py.File(old) as a, h5py.File(new) as f:
        check(int(f.attrs["layout_version"]) == 2, "layout_version")
        for name in ("series/step", "series/stage", "stages/first_row", "stages/steps",
                     "breaks/step", "final/bonds/bond_alive"):
            check(f[name].dtype == np.int64, f"{name}: {f[name].dtype}")
            check(np.array_equal(f[name][()], a[name][()]), f"{name}: values")
        check(f["series/p"].dtype == np.float64, "series/p stays float64")
        check([x.decode() for x in f["study/stages/status"][()]] == ["ran", "kept"],
              "a study's stage status stays words")
        check(f["series/p"][()].tobytes() == a["series/p"][()].tobytes(), "series/p bitwise")
        check(f["breaks/ball_id"].shape == (2, 2), "breaks/ball_id n x 2")
        check(f["breaks/ball_id"][()].tolist() == [[0, 1], [3, 4]], "breaks/ball_id pairs")
        check("force" not in f["breaks"], "breaks/force gone")
        check(f["breaks/normal_force"][()].tobytes() == a["breaks/force"][:, 0].tobytes(),
              "normal_force bitwise")
        check(f["breaks/shear_force"][()].tobytes() == a["breaks/force"][:, 1].tobytes(),
              "shear_force bitwise")
        check(f["breaks/normal_force"].attrs["unit"] == "N", "unit kept")
        check("ball_id_shape" not in f["breaks"].attrs and
              "force_columns" not in f["breaks"].attrs, "layout-1 attributes gone")
        check(f["breaks"].attrs["mode_codes"] == "0 tensile, 1 shear", "mode_codes kept")
        check(f["final/bonds/ball_id"].shape == (3, 2), "bond pairs n x 2")
        for k, v in (("n_balls", 351), ("sample_seed", 7), ("seed", 12)):
            check(isinstance(f.attrs[k], np.integer) and f.attrs[k] == v, f"attribute {k}")
        check(isinstance(f["probes/a"].attrs["steps"], np.integer), "probe steps")
        check(f.attrs["grain_diameter"] == 3e-4, "real attributes stay")
        check(f["parameters"].attrs["sample.seed"] == "7", "parameters stay text")
    # In place, then once more: the second run changes nothing.
    shutil.copy(old, new)
    check(upgrade(new).returncode == 0, "in place")
    r = upgrade(new)
    check(r.returncode == 0 and "already record layout 2" in r.stderr, r.stderr)


def test_refuses_fractions():
    bad = os.path.join(A.work, "fraction.h5")
    with h5py.File(bad, "w") as f:
        f.attrs["kind"] = "dem_run"
        f["series/step"] = np.array([0.0, 0.5])
    before = open(bad, "rb").read()
    r = upgrade(bad)
    check(r.returncode == 1 and "series/step" in r.stderr, r.stderr)
    check(open(bad, "rb").read() == before, "the old file is left as it was")


def test_committed_records_are_layout_2():
    sys.path.insert(0, os.path.join(A.source, "tools"))
    import upgrade_records as u  # noqa: E402
    for rel in ("tests/calibration/data/lab_demo.h5", "examples/bench/granular20k_initial.h5"):
        path = os.path.join(A.source, rel)
        with h5py.File(path) as f:
            check(int(f.attrs["layout_version"]) == 2, f"{rel}: layout_version")
            bad = []

            def visit(name, obj):
                if isinstance(obj, h5py.Dataset) and name.rsplit("/", 1)[-1] in u.INTEGER_NAMES:
                    if obj.dtype != np.int64:
                        bad.append(f"{name}: {obj.dtype}")
            f.visititems(visit)
            check(not bad, f"{rel}: {bad}")
            for k in u.INTEGER_ATTRIBUTES & set(f.attrs.keys()):
                check(isinstance(f.attrs[k], np.integer), f"{rel}: attribute {k}")


def main():
    global A
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    A = ap.parse_args()
    os.makedirs(A.work, exist_ok=True)
    failed = 0
    for t in (test_converts_each_form, test_refuses_fractions, test_committed_records_are_layout_2):
        try:
            t()
            print(f"ok {t.__name__}")
        except AssertionError as exc:
            failed += 1
            print(f"FAILED {t.__name__}: {exc}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
