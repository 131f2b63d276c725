# Paper scale (docs/soil-paper.md): 159 HCP-57 grains (d = 0.1 mm, D = 0.5 mm) at macro void
# ratio 0.5 in the six walls of the e0 box with no initial stress, as the seed paper's sample
# (section 4: "forces only started to develop after about 15 % vertical compression"). The
# laboratory inputs redraw the bond strengths on this one packing (bond_strength beside
# sample.file: the same grain seeds), so every bond scheme is tested on the same grains.
#   clastic prepare prepare_159.yaml
grain: {lattice: hcp, ball_diameter: 1.0e-4, seed: 1}
bond_strength: {scheme: flaws, normal_strength: 2.1, shear_strength: 2.1}
sample: {n_grains: 159, e0: 0.5, initial_stress: 0}
