# A small soil sample (seconds to prepare): 30 HCP-57 grains at macro void ratio 0.5 with the
# seed paper's flaw scheme, brought to 100 kPa by the servo walls alone (e_control none: e is
# wherever the compaction at the grains' friction stops, below 0.5; the friction control that
# meets e0 is not measured on HCP-57 grains: prepare_e0_stress.yaml shows it on small grains).
# `clastic prepare prepare_30.yaml` (docs/soil-samples.md).
grain:
  lattice: hcp
  ball_diameter: 1.0e-4
  seed: 1
bond_strength:
  scheme: flaws
sample:
  n_grains: 30
  e0: 0.5
  initial_stress: 1.0e5
  e_control: none
