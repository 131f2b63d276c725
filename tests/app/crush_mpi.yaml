# Quick population for the test app.crush_mpi_one_vs_two_ranks (6 grains, a fast platen: this
# checks that ranks do not change the results, not the physics of the speed).
grain:
  lattice: hcp
  cutoff_ratio: 2.0
  ball_diameter: 1.0e-4
  orientation: random
  seed: 7
bond_strength:
  scheme: flaws
  normal_strength: 0.5
  shear_strength: 0.5
crush:
  platen_speed: 0.4
  n_grains: 6
  threads: 1
  curves: 3
  post_failure_strain: 0.01
