# The soil sample of the paper's 1D compression test: 159 HCP-57 grains at macro void ratio 0.5 with
# the seed paper's flaw scheme, left at rest in the box of e0 with no initial stress (the paper's setting). `clastic prepare prepare_159.yaml`
# (docs/soil-samples.md).
grain:
  lattice: hcp
  ball_diameter: 1.0e-4
  seed: 1
bond_strength:
  scheme: flaws
sample:
  n_grains: 159
  e0: 0.5
  initial_stress: 0     # the paper: the sample sits in its e0 box with no initial stress (e = e0)
