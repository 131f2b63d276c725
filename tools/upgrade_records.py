#!/usr/bin/python3
"""Convert Clastic records of record layout 1 (written before the root attribute
layout_version) to layout 2 (docs/records.md, "Layout versions"), without rerunning anything:

    tools/upgrade_records.py OLD.h5 [OLD2.h5 ...]          (in place)
    tools/upgrade_records.py OLD.h5 -o NEW.h5

Layout 2 changes only how values are stored, never the values:
  * every dataset named by an integer quantity of the glossary (step, stage, steps, counts,
    ids, seeds, codes, flags: the int64 rows of docs/records.md) is int64 instead of float64;
  * every /breaks group has one layout: ball_id n x 2 (ball i, ball j), normal_force and
    shear_force instead of force (n x 2); the attributes ball_id_shape and force_columns go;
  * final/bonds/ball_id (a sample record's bond pairs) is n x 2;
  * the count, step and seed attributes (n_balls, n_bonds, n_grains, steps, sample_seed,
    seed, ...) are int64; a sample record's seed attribute is an integer, not a string;
  * the root attribute layout_version = 2.
A float64 value that is not a whole number where an integer is expected is an error (nothing
is written). A crush record of layout 1 did not store the ball pairs of its breaks: its
/breaks/ball_id stays absent (said on stderr). The file is written under a temporary name and
renamed, so an interrupted conversion leaves the old file as it was.
"""
import argparse
import os
import sys

import h5py
import numpy as np

LAYOUT = 2

# The int64 names of the glossary (core/src/glossary.cpp, docs/records.md) at layout 2.
INTEGER_NAMES = {
    "step", "iterations", "substeps", "cuts", "stage", "stage_status",
    "bonds_intact", "bonds_broken", "n_contacts", "n_grain_contacts", "n_wall_contacts", "steps",
    "converged", "first_row", "last_row", "n_rebuilds", "bond_alive", "ball_id", "grain_id",
    "mode", "n_fragments", "largest_fragment", "failed", "seed", "periodic", "significand",
    "exponent", "bond_state", "image", "dofs", "cutbacks", "evaluations",
}

# Attributes that hold counts, steps, indices, flags or seeds.
INTEGER_ATTRIBUTES = {
    "n_grains", "n_balls", "n_bonds", "n_rebuilds", "sample_seed", "seed", "steps", "mpi_ranks",
    "e_control_met", "e_control_kept", "material_evaluations", "dofs", "cells", "ranks", "n",
    "n_residuals", "evaluations", "starts_at_optimum", "threads", "resumed_at_step",
}
DROPPED_ATTRIBUTES = {"ball_id_shape", "force_columns"}


class UpgradeError(Exception):
    pass


def layout_of(f):
    v = f.attrs.get("layout_version")
    return 1 if v is None else int(np.asarray(v).reshape(-1)[0])


def whole(values, where):
    """float values as int64, each a whole number (else an UpgradeError naming `where`)."""
    a = np.asarray(values)
    if a.dtype.kind in "iu":
        return a.astype(np.int64)
    if a.dtype.kind != "f":
        raise UpgradeError(f"{where}: {a.dtype} where an integer quantity is expected")
    if a.size and not (np.all(np.isfinite(a)) and np.all(a == np.trunc(a))):
        raise UpgradeError(f"{where}: not whole numbers where an integer quantity is expected")
    return a.astype(np.int64)


def integer_attribute(value, where):
    if isinstance(value, (bytes, np.bytes_)):
        value = value.decode()
    if isinstance(value, str):
        try:
            return np.int64(int(value))
        except ValueError as exc:
            raise UpgradeError(f"{where}: '{value}' is not an integer") from exc
    a = whole(np.asarray(value).reshape(-1), where)
    return np.int64(a[0]) if a.size == 1 else a


def copy_attributes(src, dst, where):
    parameters = src.name == "/parameters"  # every parameter stays text, as written
    for k, v in src.attrs.items():
        if k in DROPPED_ATTRIBUTES and not parameters:
            continue
        if not parameters and (k in INTEGER_ATTRIBUTES or k.startswith("first_step_")):
            v = integer_attribute(v, f"{where} attribute {k}")
        dst.attrs[k] = v


def create(dst_group, name, src, data):
    """A dataset like `src` (its filters where it had a chunked layout) holding `data`."""
    kw = {}
    if src.chunks is not None and data.ndim == len(src.chunks) and data.size:
        kw = dict(chunks=tuple(min(c, max(1, n)) for c, n in zip(src.chunks, data.shape)),
                  compression=src.compression, compression_opts=src.compression_opts,
                  shuffle=src.shuffle)
    if data.dtype.kind in "OSU":
        d = dst_group.create_dataset(name, data=data, dtype=src.dtype, **kw)
    else:
        d = dst_group.create_dataset(name, data=data, **kw)
    return d


def copy_group(src, dst, notes):
    path = src.name
    copy_attributes(src, dst, path)
    is_breaks = path.rsplit("/", 1)[-1] == "breaks"
    is_bonds = path.endswith("/final/bonds")
    for name, obj in src.items():
        where = f"{obj.name}"
        if isinstance(obj, h5py.Group):
            copy_group(obj, dst.create_group(name), notes)
            continue
        data = obj[()]
        if is_breaks and name == "force":
            f = np.asarray(data, dtype=np.float64).reshape(-1, 2)
            for col, new in ((0, "normal_force"), (1, "shear_force")):
                d = create(dst, new, obj, np.ascontiguousarray(f[:, col]))
                d.attrs["unit"] = obj.attrs.get("unit", "N")
                d.attrs["description"] = (
                    "normal force of a contact or bond, compression positive" if col == 0
                    else "magnitude of the shear force of a contact or bond")
            continue
        if name in INTEGER_NAMES:
            data = whole(data, where)
            if name == "ball_id" and (is_breaks or is_bonds) and data.ndim == 1:
                if data.size % 2:
                    raise UpgradeError(f"{where}: {data.size} ids, not pairs")
                data = data.reshape(-1, 2)
        d = create(dst, name, obj, np.asarray(data))
        copy_attributes(obj, d, where)
    if is_breaks and "ball_id" not in src and "step" in src:
        notes.append(f"{path}: layout 1 did not store the ball pairs of these breaks; "
                     "ball_id stays absent")


def upgrade(src_path, dst_path):
    """Write the layout-2 form of src_path to dst_path; returns notes for stderr."""
    notes = []
    with h5py.File(src_path, "r") as src:
        if "kind" not in src.attrs:
            raise UpgradeError(f"{src_path}: not a clastic record (no root attribute kind)")
        v = layout_of(src)
        if v == LAYOUT:
            notes.append(f"{src_path}: already record layout {LAYOUT}")
            return notes, False
        if v > LAYOUT:
            raise UpgradeError(f"{src_path}: record layout {v}, newer than this script's")
        d = os.path.dirname(os.path.abspath(dst_path))
        tmp = os.path.join(d, f".{os.path.basename(dst_path)}.part-{os.getpid()}")
        try:
            with h5py.File(tmp, "w") as dst:
                copy_group(src, dst, notes)
                dst.attrs["layout_version"] = np.int64(LAYOUT)
        except BaseException:
            if os.path.exists(tmp):
                os.remove(tmp)
            raise
    os.replace(tmp, dst_path)
    return notes, True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("records", nargs="+", help="records of layout 1")
    ap.add_argument("-o", "--output", help="where the converted record goes (one record only)")
    a = ap.parse_args(argv)
    if a.output and len(a.records) != 1:
        ap.error("-o takes one record")
    rc = 0
    for path in a.records:
        try:
            notes, done = upgrade(path, a.output or path)
            for n in notes:
                print(n, file=sys.stderr)
            if done:
                print(f"{path}: converted to record layout {LAYOUT}"
                      + (f" in {a.output}" if a.output else ""))
        except (UpgradeError, OSError) as exc:
            print(f"error: {exc}", file=sys.stderr)
            rc = 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
