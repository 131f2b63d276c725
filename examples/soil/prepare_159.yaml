# The soil sample of the paper's 1D compression test: 159 HCP-57 grains at macro void ratio 0.5 with
# the seed paper's flaw scheme, brought to 100 kPa. `clastic prepare prepare_159.yaml`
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
  initial_stress: 1.0e5
