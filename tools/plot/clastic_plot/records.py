"""Reading Clastic records (HDF5, docs/records.md) with h5py.

Every record has a root attribute `kind`: lab (docs/lab-tests.md), sample (docs/soil-samples.md),
calibration (docs/calibration.md), element_test (docs/element-test.md), fem (docs/fem.md), crush
(docs/grains.md), dem_run (docs/dem-scenes.md) and study (docs/plotting.md). Strings come back
from h5py as bytes or str depending on how they were stored; `text` makes them str.
"""
import os

import h5py
import numpy as np

KINDS = ("lab", "sample", "calibration", "element_test", "fem", "crush", "dem_run", "study")


class RecordError(Exception):
    """A record that cannot be read for the figure asked for (missing, foreign, wrong kind)."""


def text(x):
    """A str from an HDF5 string (bytes, str, numpy scalar or one-element array)."""
    if isinstance(x, np.ndarray):
        x = x.reshape(-1)[0] if x.size == 1 else x
    if isinstance(x, (bytes, np.bytes_)):
        return x.decode("utf-8", "replace")
    return str(x)


def strings(ds):
    """A dataset (or array) of strings as a list of str."""
    values = ds[()] if isinstance(ds, h5py.Dataset) else ds
    return [text(v) for v in np.atleast_1d(values)]


def attrs(obj):
    """The attributes of a group or dataset, strings decoded."""
    out = {}
    for k in obj.attrs.keys():
        v = obj.attrs[k]
        if isinstance(v, (bytes, np.bytes_, str)):
            v = text(v)
        elif isinstance(v, np.ndarray) and v.size == 1 and v.dtype.kind in "fiu":
            v = v.reshape(-1)[0].item()
        elif isinstance(v, np.generic):
            v = v.item()
        out[k] = v
    return out


def open_record(path):
    """The record at `path` opened read-only; a RecordError naming it when that fails."""
    if not os.path.exists(path):
        raise RecordError(f"{path}: no such file")
    try:
        return h5py.File(path, "r")
    except OSError as exc:
        raise RecordError(f"{path}: not an HDF5 record ({exc})") from exc


def kind_of(f):
    return text(f.attrs["kind"]) if "kind" in f.attrs else ""


# The record layout this reader draws (root attribute layout_version, docs/records.md).
LAYOUT = 2


def require_layout(f, path):
    """A RecordError naming the file unless it has this reader's record layout."""
    v = f.attrs.get("layout_version")
    v = 1 if v is None else int(np.asarray(v).reshape(-1)[0])
    if v < LAYOUT:
        raise RecordError(f"{path}: record layout {v} (no layout_version {LAYOUT}): written by an "
                          "older clastic; convert with clastic-upgrade-records "
                          "(tools/upgrade_records.py)")
    if v > LAYOUT:
        raise RecordError(f"{path}: record layout {v}: written by a newer clastic (this "
                          f"clastic-plot reads layout {LAYOUT})")


def require_kind(f, path, kinds, command):
    """The record's kind, which must be one of `kinds` (else a RecordError naming what fits),
    in this reader's record layout (require_layout)."""
    require_layout(f, path)
    k = kind_of(f)
    if k not in kinds:
        hint = SUBCOMMAND_OF.get(k)
        raise RecordError(
            f"{path}: a record of kind '{k or '?'}'; `clastic-plot {command}` reads "
            f"{' or '.join(kinds)} records" + (f" (try `clastic-plot {hint}`)" if hint else ""))
    return k


# Which subcommand draws a kind by default.
SUBCOMMAND_OF = {"lab": "lab", "sample": "dem", "dem_run": "dem", "calibration": "calibration",
                 "element_test": "element", "fem": "fem", "crush": "weibull", "study": "report"}


def group_arrays(g):
    """Every dataset directly in group `g` as a numpy array (strings as lists of str)."""
    out = {}
    for k, v in g.items():
        if isinstance(v, h5py.Dataset):
            out[k] = strings(v) if v.dtype.kind in "OSU" else np.asarray(v[()])
    return out


def parameters(f):
    """The /parameters group's attributes (every input parameter, as text)."""
    return {k: text(v) for k, v in f["parameters"].attrs.items()} if "parameters" in f else {}


def parameter(f, key, default=None):
    """One input parameter as a float (or `default` where absent or not a number)."""
    p = parameters(f)
    try:
        return float(p[key])
    except (KeyError, ValueError):
        return default


def stages(f):
    """The /stages table as a list of dicts, one per stage (lab, element_test, sample)."""
    if "stages" not in f:
        return []
    cols = group_arrays(f["stages"])
    n = max((len(v) for v in cols.values()), default=0)
    return [{k: v[i] for k, v in cols.items() if len(v) == n} for i in range(n)]


def stage_rows(stage):
    """The rows of one lab stage in /series (first_row..last_row inclusive)."""
    return slice(int(stage["first_row"]), int(stage["last_row"]) + 1)


def lab_probes(f):
    """{name: series dict + the probe's attributes under 'attrs'} of a lab record's fan."""
    out = {}
    if "probes" not in f:
        return out
    for name in sorted(f["probes"].keys()):
        g = f["probes"][name]
        s = group_arrays(g["series"])
        s["attrs"] = attrs(g)
        out[name] = s
    return out


def study_dir(study_path):
    """The folder the paths inside a study record are relative to."""
    return os.path.dirname(os.path.abspath(study_path))
