"""Records for the clastic-plot tests: the ones `clastic` writes on tiny inputs, and synthetic
ones written here with h5py in the documented layouts (docs/records.md, docs/lab-tests.md,
docs/grains.md, docs/fem.md, docs/plotting.md for the study record)."""
import os
import shutil
import subprocess

import h5py
import numpy as np

STR = h5py.string_dtype()

CALIBRATION_YAML = """\
# breakage Cam Clay, two free parameters, two starts: a calibration record with /contours in ~1 s
material: {model: breakage_cam_clay, compression: ln_e_ln_p, lambda_e: 0.033, kappa_e: 0.015,
           M: 2.0, M_yield: 0.9, nu: 0.25, n_B: 1.3, p_B: 1.8e8}
free:
  - {name: M_yield, lo: 0.3, hi: 2.5}
  - {name: p_B, lo: 1.0e6, hi: 1.0e10}
data:
  - {record: lab_demo.h5, stages: [load, unload], probes: [a, f, g]}
contours: {basis: points, levels: [0.005, 0.01]}
optimiser: {starts: 2, seed: 1, threads: 1, global_check: false, profiles: false}
"""

OEDOMETER_YAML = """\
material: {M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}
initial: {p0: 1.0e6, e0: 0.9}
stages:
  - {type: isotropic, until: p, value: 2.0e6, increments: 50}
  - {type: oedometric, until: sigma_a, value: 40.0e6, increments: 200}
  - {type: oedometric, until: sigma_a, value: 10.0e6, increments: 100}
"""

FEM_YAML = """\
mesh: {dim: 2, degree: 1, shape: footing, lx: 4, ly: 3, nx: 4, ny: 3, footing_half_width: 1.0}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, elasticity: constant_poisson, nu: 0.25}
initial_stress: {kind: geostatic, unit_weight: 1.0e4, surcharge: 2.0e4, k0: 0.5, ocr: 1.5, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.1, load_step_max: 0.1, load_step_min: 1.0e-5}
output: {directory: fem, basename: footing, monitor_face: footing, vtu_every: 5}
boundary:
  - {face: x0, kind: displacement, component: x}
  - {face: x1, kind: displacement, component: x}
  - {face: y0, kind: displacement, component: x}
  - {face: y0, kind: displacement, component: y}
  - {face: surface, kind: pressure, value: 2.0e4}
  - {face: footing, kind: displacement, component: x}
  - {face: footing, kind: displacement, component: y, rate: -0.1}
"""


def run(cmd, cwd):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")


def root(f, kind):
    f.attrs["kind"] = kind
    f.attrs["clastic_version"] = "test"
    f.attrs["layout_version"] = np.int64(2)  # docs/records.md
    f.attrs["units"] = "SI"


def integers(*names, **columns):
    """The columns, those named (integer quantities of the glossary) as int64."""
    return {k: np.asarray(v, dtype=np.int64 if k in names else float) for k, v in columns.items()}


def write_lab_1d(path):
    """A lab record: an isotropic stage (rows 0-19) then a 1D stage (rows 20-79) whose K0 falls
    from 0.9 to 0.4 with sigma_v, then 1D unloading (rows 80-99)."""
    n_iso, n_1d, n_un = 20, 60, 20
    p_iso = np.linspace(1e5, 2e6, n_iso)
    sv = np.concatenate([p_iso, np.linspace(2e6, 40e6, n_1d), np.linspace(40e6, 10e6, n_un)])
    k0 = np.concatenate([np.ones(n_iso), np.linspace(0.9, 0.4, n_1d), np.linspace(0.4, 0.7, n_un)])
    sh = k0 * sv
    p, q = (sv + 2 * sh) / 3, sv - sh
    ev = np.concatenate([np.linspace(0, 0.01, n_iso), np.linspace(0.01, 0.2, n_1d),
                         np.linspace(0.2, 0.19, n_un)])
    b = np.concatenate([np.zeros(n_iso), np.linspace(0, 0.1, n_1d), np.full(n_un, 0.1)])
    with h5py.File(path, "w") as f:
        root(f, "lab")
        for k, v in integers("step", p=p, q=q, sigma_v=sv, sigma_h=sh, k0=k0, eps_v=ev, eps_1=ev,
                             breakage=b, e_macro=0.6 - 1.6 * ev, step=np.arange(len(p))).items():
            f[f"series/{k}"] = v
        f.create_dataset("stages/stage_type", data=["isotropic", "oedometer", "oedometer"],
                         dtype=STR)
        f.create_dataset("stages/stage_name", data=["pack", "load_1d", "unload_1d"], dtype=STR)
        f["stages/first_row"] = np.array([0, n_iso - 1, n_iso + n_1d - 1], dtype=np.int64)
        f["stages/last_row"] = np.array([n_iso - 1, n_iso + n_1d - 1, n_iso + n_1d + n_un - 1],
                                        dtype=np.int64)


def write_crush(path, n=30, seed=3):
    """A crush record's /weibull groups (docs/grains.md, write_weibull) for Weibull(m = 3,
    sigma0 = 20 MPa) strengths: the rank fit by least squares, the ML fit by scipy."""
    from scipy import stats

    rng = np.random.default_rng(seed)
    s = np.sort(20e6 * rng.weibull(3.0, n))[::-1]  # strongest first
    ps = np.arange(1, n + 1) / (n + 1)
    x, y = np.log(s), np.log(-np.log(ps))
    m, c = np.polyfit(x, y, 1)
    r2 = np.corrcoef(x, y)[0, 1] ** 2
    shape, _, scale = stats.weibull_min.fit(s, floc=0)
    with h5py.File(path, "w") as f:
        root(f, "crush")
        f["grains/strength"] = s[::-1]
        g = f.create_group("weibull/rank")
        g["strength"] = s
        g["strength"].attrs["unit"] = "Pa"
        g["survival_probability"] = ps
        g["weibull_modulus"] = [m]
        g["weibull_scale"] = [np.exp(-c / m)]
        g["r_squared"] = [r2]
        g = f.create_group("weibull/mle")
        g["weibull_modulus"] = [shape]
        g["weibull_scale"] = [scale]
        g["weibull_modulus_ci"] = [0.8 * shape, 1.2 * shape]
        g["weibull_scale_ci"] = [0.9 * scale, 1.1 * scale]
        g.attrs["confidence"] = 0.95


def write_fem(path):
    """A fem record of a strip footing (half model, B/2 = 0.5 m) in the docs/fem.md layout."""
    n = 11
    s = np.linspace(0, 0.05, n)
    load = 2e4 + 1e6 * s
    xy = np.array([[x, y] for y in (0.5, 1.5) for x in (0.25, 0.75, 1.5)])
    with h5py.File(path, "w") as f:
        root(f, "fem")
        f.attrs["status"] = "completed"
        f.attrs["message"] = ""
        for k, v in dict(time=np.linspace(0, 1, n), load=load, settlement=s,
                         p=np.linspace(1e5, 2e5, n), q=np.linspace(0, 1e5, n),
                         eps_v=np.linspace(0, 0.01, n), eps_q=np.linspace(0, 0.02, n)).items():
            f[f"series/{k}"] = v
        f["final/position"] = xy
        f["final/yielding"] = np.array([1.0, 1, 0, 0, 0, 0])
        f["final/p"] = np.full(6, 1e5)
        f["final/q"] = np.full(6, 5e4)
        f["final/eps_q_p"] = np.linspace(0, 0.01, 6)
        g = f.create_group("parameters")
        g.attrs["mesh.shape"] = "footing"
        g.attrs["mesh.footing_half_width"] = "0.5"
        g.attrs["mesh.dim"] = "2"
        g.attrs["mesh.axisymmetric"] = "false"


def write_sample(path):
    """A prepare record (kind sample, docs/soil-samples.md): three stages of equilibrium checks."""
    n = 30
    stage = np.repeat([1.0, 2.0, 3.0], 10)
    with h5py.File(path, "w") as f:
        root(f, "sample")
        for k, v in integers("stage", "step", "bonds_broken", stage=stage,
                             step=100 * np.arange(n), time=1e-6 * np.arange(n),
                             unbalanced=np.geomspace(1.0, 1e-3, n),
                             e_macro=np.linspace(0.8, 0.5, n), p=np.geomspace(1e3, 1e5, n),
                             kinetic_energy=np.geomspace(1e-6, 1e-12, n),
                             bonds_broken=np.floor(np.linspace(0, 3, n))).items():
            f[f"series/{k}"] = v
        f.create_dataset("stages/stage_name", data=["placement", "expansion", "strong_bonds",
                                                    "initial_stress"], dtype=STR)


def write_dem_run(path):
    """A dem run record (kind dem_run, docs/dem-scenes.md)."""
    n = 25
    t = np.linspace(0, 1e-3, n)
    with h5py.File(path, "w") as f:
        root(f, "dem_run")
        for k, v in integers("step", "bonds_broken", "n_contacts", step=np.arange(n) * 10,
                             time=t, p=1e5 * (1 + t / 1e-3),
                             q=2e4 * t / 1e-3, kinetic_energy=1e-6 * np.exp(-t / 1e-4),
                             strain_energy=1e-5 * t / 1e-3, boundary_work=1.2e-5 * t / 1e-3,
                             unbalanced=np.geomspace(1, 1e-4, n),
                             bonds_broken=np.floor(np.linspace(0, 5, n)),
                             n_contacts=np.full(n, 40)).items():
            f[f"series/{k}"] = v


def write_study(study_dir, calibration, with_fem=True):
    """STUDY_DIR/study.h5 in the layout of docs/plotting.md, over records copied beside it:
    lab.h5 (lab_demo), lab_1d.h5, crush.h5, calibration.h5, fem/footing.h5 with its ParaView
    folder. The /compare curves are the calibration record's paths (observed, model) with an
    FE curve offset from the model."""
    os.makedirs(study_dir, exist_ok=True)
    shutil.copy(calibration, os.path.join(study_dir, "calibration.h5"))
    write_lab_1d(os.path.join(study_dir, "lab_1d.h5"))
    write_crush(os.path.join(study_dir, "crush.h5"))
    os.makedirs(os.path.join(study_dir, "fem", "footing_vtu"), exist_ok=True)
    write_fem(os.path.join(study_dir, "fem", "footing.h5"))
    with open(os.path.join(study_dir, "fem", "footing_vtu", "footing.pvd"), "w") as fh:
        fh.write("<VTKFile/>\n")
    with h5py.File(os.path.join(study_dir, "calibration.h5"), "r") as c, \
            h5py.File(os.path.join(study_dir, "study.h5"), "w") as f:
        root(f, "study")
        f.attrs["name"] = "plot-test"
        f.attrs["input_text"] = "name: plot-test\nstages: [...]  # <the study YAML>\n"
        names = ["sample", "lab", "lab_1d", "crush", "calibrate", "compare"]
        kinds = ["prepare", "lab", "lab", "lab", "calibrate", "compare"]
        recs = ["sample.h5", "lab.h5", "lab_1d.h5", "crush.h5", "calibration.h5", "study.h5"]
        if with_fem:
            names.append("fem")
            kinds.append("fem")
            recs.append("fem/footing.h5")
        n = len(names)
        f.create_dataset("stages/stage_name", data=names, dtype=STR)
        f.create_dataset("stages/stage_kind", data=kinds, dtype=STR)
        f.create_dataset("stages/status", data=(["ran", "cached", "resumed"] * n)[:n], dtype=STR)
        f.create_dataset("stages/key", data=[f"{i:016x}" for i in range(n)], dtype=STR)
        f.create_dataset("stages/record", data=recs, dtype=STR)
        f["stages/wall_time"] = np.arange(1.0, n + 1)
        f["stages/cpu_time"] = 2 * np.arange(1.0, n + 1)
        g = f.create_group("fits/bcc")
        g.attrs["model"] = "breakage_cam_clay"
        g.attrs["record"] = "calibration.h5"
        for k in ("parameter_name", "estimate", "lower", "upper", "correlation"):
            src = c["fit"][k]
            if k == "parameter_name":
                g.create_dataset(k, data=[x.decode() if isinstance(x, bytes) else x
                                          for x in src[()]], dtype=STR)
            else:
                g[k] = src[()]
        rows = []
        for path in ("a", "g"):
            pg = c["paths"][path]
            h = f.create_group(f"compare/dem/{path}")
            h.attrs["control"] = pg.attrs["control"]
            h.attrs["dp"] = pg.attrs["dp"]
            h.attrs["dq"] = pg.attrs["dq"]
            for q in ("p", "q", "eps_a", "eps_v", "eps_q", "e", "breakage"):
                h[f"observed/{q}"] = pg["observed"][q][()]
                h[f"bcc/{q}"] = pg["model"][q][()]
                if with_fem:
                    h[f"fem_bcc/{q}"] = pg["model"][q][()] * 1.01
                for model in ("bcc",):
                    d = pg["model"][q][()] - pg["observed"][q][()]
                    rows.append(("dem", path, model, q, float(np.sqrt(np.mean(d * d))),
                                 float(np.max(np.abs(d)))))
        for k, col in zip(("run", "path", "model", "quantity"), zip(*rows)):
            f.create_dataset(f"errors/{k}", data=list(col[:]), dtype=STR)
        f["errors/rms"] = np.array([r[4] for r in rows])
        f["errors/max_abs"] = np.array([r[5] for r in rows])
        if with_fem:
            g = f.create_group("fem/footing")
            g.attrs["record"] = "fem/footing.h5"
            g.attrs["vtu"] = "fem/footing_vtu"
            g.attrs["fit"] = "bcc"


def make(work, clastic, data_dir, with_fem):
    """Every record the tests read, under `work`."""
    os.makedirs(work, exist_ok=True)
    shutil.copy(os.path.join(data_dir, "lab_demo.h5"), os.path.join(work, "lab_demo.h5"))
    with open(os.path.join(work, "calibration.yaml"), "w") as fh:
        fh.write(CALIBRATION_YAML)
    run([clastic, "calibrate", "calibration.yaml", "-o", "calibration.h5", "-q"], work)
    run([clastic, "element-test", "--demo", "-o", "element.h5", "-q"], work)
    with open(os.path.join(work, "oedometer.yaml"), "w") as fh:
        fh.write(OEDOMETER_YAML)
    run([clastic, "element-test", "oedometer.yaml", "-o", "oedometer.h5", "-q"], work)
    if with_fem:
        with open(os.path.join(work, "fem.yaml"), "w") as fh:
            fh.write(FEM_YAML)
        run([clastic, "fem", "fem.yaml", "-q"], work)
    write_lab_1d(os.path.join(work, "lab_1d.h5"))
    write_crush(os.path.join(work, "crush.h5"))
    write_sample(os.path.join(work, "sample.h5"))
    write_dem_run(os.path.join(work, "dem_run.h5"))
    study = os.path.join(work, "study")
    shutil.rmtree(study, ignore_errors=True)
    write_study(study, os.path.join(work, "calibration.h5"))
    shutil.copy(os.path.join(work, "lab_demo.h5"), os.path.join(study, "lab.h5"))
    write_bare_study(os.path.join(work, "study_bare"))


def write_bare_study(bare):
    """A study whose parts are missing: no /compare, /errors, /fem or /fits, a lab record
    absent."""
    shutil.rmtree(bare, ignore_errors=True)
    os.makedirs(bare)
    with h5py.File(os.path.join(bare, "study.h5"), "w") as f:
        root(f, "study")
        f.attrs["name"] = "bare"
        f.create_dataset("stages/stage_name", data=["lab"], dtype=STR)
        f.create_dataset("stages/stage_kind", data=["lab"], dtype=STR)
        f.create_dataset("stages/status", data=["ran"], dtype=STR)
        f.create_dataset("stages/key", data=["00"], dtype=STR)
        f.create_dataset("stages/record", data=["missing_lab.h5"], dtype=STR)
        f["stages/wall_time"] = [1.0]
        f["stages/cpu_time"] = [1.0]
