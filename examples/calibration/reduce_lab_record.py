#!/usr/bin/env python3
"""Reduce a `clastic lab` record to what the calibration reads (docs/calibration.md).

    /usr/bin/python3 reduce_lab_record.py lab.h5 reduced.h5 [--every N]
Keeps the root attributes (provenance: kind, version, input, parameters), the main series'
columns p, q, eps_1, eps_v, eps_q, e_macro, breakage and stage, the stage table, and the same
columns of every probe with its attributes (dp, dq, control, stop_reason); every N-th row (the
first and last rows of each stage and probe always kept). No break events, no wall stresses.
"""
import argparse

import h5py
import numpy as np

COLUMNS = ("p", "q", "eps_1", "eps_v", "eps_q", "e_macro", "breakage", "stage", "step")


def copy_attrs(src, dst):
    for k, v in src.attrs.items():
        dst.attrs[k] = v


def keep_rows(n, every, bounds=()):
    keep = np.zeros(n, dtype=bool)
    keep[::every] = True
    keep[[0, n - 1]] = True
    for b in bounds:
        if 0 <= b < n:
            keep[b] = True
    return keep


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("record")
    ap.add_argument("output")
    ap.add_argument("--every", type=int, default=1)
    a = ap.parse_args()
    with h5py.File(a.record, "r") as f:
        if int(f.attrs.get("layout_version", 1)) != 2:
            raise SystemExit(f"{a.record}: not record layout 2 (docs/records.md): written by an "
                             "older clastic; convert with clastic-upgrade-records "
                             "(tools/upgrade_records.py)")
    with h5py.File(a.record, "r") as f, h5py.File(a.output, "w") as g:
        copy_attrs(f, g)
        g.attrs["reduced_from"] = a.record
        if "parameters" in f:
            copy_attrs(f["parameters"], g.create_group("parameters"))
        first = f["stages/first_row"][:].astype(int)
        last = f["stages/last_row"][:].astype(int)
        n = len(f["series/p"])
        keep = keep_rows(n, a.every, list(first) + list(last) + list(first - 1))
        index = np.cumsum(keep) - 1  # old row -> new row
        for c in COLUMNS:
            d = g.create_dataset("series/" + c, data=f["series/" + c][:][keep])
            copy_attrs(f["series/" + c], d)
        st = g.create_group("stages")
        for name in ("stage_type", "stage_name", "stop_reason"):
            d = st.create_dataset(name, data=f["stages/" + name][:])
            copy_attrs(f["stages/" + name], d)
        for name, rows in (("first_row", first), ("last_row", last)):
            d = st.create_dataset(name, data=index[rows].astype(np.int64))  # layout 2
            copy_attrs(f["stages/" + name], d)
        for name in f.get("probes", {}):
            src = f["probes/" + name]
            dst = g.create_group("probes/" + name)
            copy_attrs(src, dst)
            m = len(src["series/p"])
            k = keep_rows(m, a.every)
            for c in COLUMNS:
                d = dst.create_dataset("series/" + c, data=src["series/" + c][:][k])
                copy_attrs(src["series/" + c], d)
        if "probes" in f:
            copy_attrs(f["probes"], g["probes"])
    print(f"wrote {a.output}: {keep.sum()} of {n} main rows")


if __name__ == "__main__":
    main()
