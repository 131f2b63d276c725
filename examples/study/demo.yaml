# The README main job's study (docs/study.md): from grains to continuum on 27 crushable grains
# in a few minutes on 2 cores.
#   build/app/clastic study examples/study/demo.yaml -o out/study
# Stages: the sample (prepared as the seed paper does, docs/soil-samples.md); two laboratory
# runs side by side (docs/lab-tests.md): isotropic loading to 8 MPa, unloading to OCR 2 and a
# fan of four probes, and a 1D compression; MCC and breakage Cam Clay fitted to the first, with
# the breakage contours of its probes (docs/calibration.md; the breakage fit without profiles
# to keep the demo short); every DEM path replayed by each fitted model's element test, probes
# f and g on the deal.II specimen with both fits, and the footing with the fitted MCC. Rerun
# after an edit: only the stages the edit reaches run again.
study:
  name: demo
crush:
  # 20 grains of the sample's kind crushed one by one between platens: their Weibull modulus
  # (docs/grains.md).
  grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, orientation: random, seed: 11}
  bond_strength: {scheme: flaws, normal_strength: 5, shear_strength: 5}
  crush: {n_grains: 20}
sample:
  prepare:
    grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}
    bond_strength: {scheme: flaws, normal_strength: 5, shear_strength: 5}
    sample: {n_grains: 27, e0: 0.5, initial_stress: 0, expansion_steps: 2000, relax_steps: 4000}
lab:
  isotropic:
    lab: {measure_every: 20, servo_v_max: 1.0}
    stages:
      - {type: isotropic, name: pack, pressure: 2.0e+6, rate: 2.0e+11}
      - {type: isotropic, name: load, pressure: 8.0e+6, rate: 2.0e+11}
      - {type: isotropic, name: unload, ocr: 2, rate: 2.0e+11}
      - type: fan
        name: demo
        strain_rate: 50
        rate: 1.0e+11
        stop: {breakage_increment: 0.02, wall_contact_lost: true, axial_strain: 0.03}
        probes:
          - {name: a, dp: 1, dq: 0}
          - {name: f, dp: 1, dq: 3}
          - {name: g, dp: 0, dq: 1}
          - {name: h, dp: -1, dq: 1}
  oedometer:
    lab: {measure_every: 20, servo_v_max: 1.0}
    stages:
      - {type: oedometer, name: 1d, strain_rate: 50, stop: {sigma_1: 1.6e+7, axial_strain: 0.1}}
calibration:
  mcc:
    material: {model: mcc, M: 1.2, lambda: 0.1, kappa: 0.02, nu: 0.25}
    free:
      - {name: lambda, lo: 0.005, hi: 1.0}
      - {name: kappa, fraction_of: lambda, lo: 0.01, hi: 0.9}
      - {name: M, lo: 0.3, hi: 2.5}
    # Probe h is left out: MCC softens on the dry side there and a stalled stress-controlled
    # replay makes the objective non-smooth (docs/calibration.md).
    data:
      - {run: isotropic, stages: [load, unload], probes: [a, f, g]}
    optimiser: {starts: 8, seed: 1, threads: 1}
    contours: {basis: points, levels: [0.005, 0.01]}
  breakage:
    material: {model: breakage_cam_clay, compression: ln_e_ln_p, lambda_e: 0.05, kappa_e: 0.02,
               M: 1.3, M_yield: 1.0, nu: 0.25, n_B: 2.0, p_B: 5.0e7}
    free:
      - {name: lambda_e, lo: 0.002, hi: 1.0}
      - {name: kappa_e, fraction_of: lambda_e, lo: 0.01, hi: 0.9}
      - {name: M, lo: 0.3, hi: 2.5}
      - {name: M_yield, lo: 0.3, hi: 2.5}
      - {name: p_B, lo: 1.0e6, hi: 1.0e10}
      - {name: n_B, lo: 0.2, hi: 6.0}
    data:
      - {run: isotropic, stages: [load, unload], probes: [a, f, g]}
    optimiser: {starts: 4, seed: 1, threads: 1, global_check: false, profiles: false}
    contours: {basis: points, levels: [0.005, 0.01]}
comparison:
  element_test: {increments: 200}
  specimen: {paths: [isotropic/f, isotropic/g], fits: [mcc, breakage], increments: 50}
fem:
  footing:
    fit: mcc
    # A strip footing on the fitted MCC (examples/fem/footing.yaml without its material).
    input:
      mesh: {dim: 2, degree: 2, shape: footing, lx: 8, ly: 6, nx: 16, ny: 12, footing_half_width: 1.0}
      integrator: {scheme: implicit}
      initial_stress: {kind: geostatic, unit_weight: 1.0e4, surcharge: 2.0e4, k0: 0.5, ocr: 1.5, e0: 0.6}
      loading: {load_factor_end: 1, load_step: 0.02, load_step_max: 0.05, load_step_min: 1.0e-5}
      solver: {tolerance: 1.0e-9}
      output: {directory: ., basename: footing, monitor_face: footing, vtu_every: 10}
      boundary:
        - {face: x0, kind: displacement, component: x}
        - {face: x1, kind: displacement, component: x}
        - {face: y0, kind: displacement, component: x}
        - {face: y0, kind: displacement, component: y}
        - {face: surface, kind: pressure, value: 2.0e4}
        - {face: footing, kind: displacement, component: x}
        - {face: footing, kind: displacement, component: y, rate: -0.2}
