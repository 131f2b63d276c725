# app.calibrate_mpi_one_vs_two_ranks (calibrate_mpi.cmake): the main job's small laboratory
# record (tests/calibration/data/lab_demo.h5, passed as --run demo=...) fitted with four
# starts, which two ranks share round-robin; the CRS2 cross-check and the profiles run on every
# rank after the exchange. The records of 1 and 2 ranks must be bitwise the same.
material: {model: mcc, M: 1.2, lambda: 0.1, kappa: 0.02, nu: 0.25}
free:
  - {name: lambda, lo: 0.005, hi: 1.0}
  - {name: kappa, fraction_of: lambda, lo: 0.01, hi: 0.9}
  - {name: M, lo: 0.3, hi: 2.5}
data:
  - {run: demo, stages: [load, unload], probes: [a, f, g]}
forward: {increments: 100}
optimiser: {starts: 4, seed: 3, threads: 1, global_check: true, profiles: true}
