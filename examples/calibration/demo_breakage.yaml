# Calibrate breakage Cam Clay on the README main job's DEM laboratory record (27 grains;
# docs/calibration.md): the compression law in ln e - ln p, the yield ellipse's own M_yield, the
# Weibull law of breakage, and the yield surfaces from the probes' breakage contours beside the
# fitted model's at the same breakage.
#   clastic calibrate examples/calibration/demo_breakage.yaml -o out/calibration_breakage.h5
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
  - {record: ../../out/lab_demo.h5, stages: [load, unload], probes: [a, f, g]}
contours: {basis: points, levels: [0.005, 0.01]}
optimiser: {starts: 8, seed: 1, threads: 2}
