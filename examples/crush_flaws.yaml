# clastic crush examples/crush_flaws.yaml: 100 HCP-57 grains with the seed paper's flaw scheme
# (per grain unflawed probability U(0.4, 1.0), flawed bonds at 5 %), crushed one by one.
grain:
  lattice: hcp
  cutoff_ratio: 2.0
  ball_diameter: 1.0e-4
  orientation: random
  seed: 1
bond_strength:
  scheme: flaws
  normal_strength: 0.5
  shear_strength: 0.5
  unflawed_min: 0.4
  unflawed_max: 1.0
  flaw_factor: 0.05
crush:
  platen_speed: 0.05
  n_grains: 100
