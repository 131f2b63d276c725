# The README main job's sample (seconds to prepare, docs/soil-samples.md): 27 grains of 13 balls
# (HCP lattice, cutoff d: a ball and its 12 neighbours, 36 bonds, D = 3 d) with the seed paper's
# flaw scheme at 5 N, prepared as the paper does and left in the box of e0 = 0.5 with no
# initial stress (initial_stress 0: the walls stay at the e0 box, e = e0 exactly).
#   clastic prepare examples/soil/prepare_demo.yaml -o out/demo.sample -r out/prepare_demo.h5
# Shorter expansion and stiffness ramp than the defaults (small grains, small overlaps).
grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}
bond_strength: {scheme: flaws, normal_strength: 5, shear_strength: 5}
sample:
  n_grains: 27
  e0: 0.5
  initial_stress: 0
  expansion_steps: 2000
  relax_steps: 4000
