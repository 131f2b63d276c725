# e0 and an initial stress both met (docs/soil-samples.md, "e0 under an initial stress"): the
# demo's 27 grains of 13 balls brought to 100 kPa at e = 0.30 +- 0.005 by the compaction friction
# search (e_control friction, the default at initial_stress > 0). Measured: 5 compactions
# (friction 0.5, 0, 0.25, 0.125, 0.0625), e = 0.2984 kept, 980,800 steps in stage 4, 48 s CPU.
#   clastic prepare examples/soil/prepare_e0_stress.yaml -o out/e0_stress.sample
# For these grains at 100 kPa the window's ends were 0.19-0.27 and 0.27-0.34 (they move with the
# placement, which depends on e0); outside it the run stops with an error naming both ends.
grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}
bond_strength: {scheme: flaws, normal_strength: 5, shear_strength: 5}
sample:
  n_grains: 27
  e0: 0.30
  initial_stress: 1.0e5
  e_tolerance: 0.005
  expansion_steps: 2000
  relax_steps: 4000
