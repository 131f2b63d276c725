# One grain of 13 balls in its box, 20 steps of isotropic loading; with --save-sample it writes a
# sample file (test app.sample_flipped_byte).
sample: {nx: 1, ny: 1, nz: 1, spacing: 1.02}
grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}
bond_strength: {scheme: flaws, normal_strength: 3, shear_strength: 3}
lab: {measure_every: 5}
stages:
  - {type: isotropic, name: pack, pressure: 1.0e+6, stop: {max_steps: 20}}
