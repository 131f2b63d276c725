# app.lab_resume_bitwise (lab_resume.cmake): 8 grains of 13 balls on a grid, packed to 2 MPa,
# loaded to 8 MPa with weak flawed bonds (3 N: bonds break across the checkpoints), then a
# fan of two probes, a (isotropic, short) and g (constant p, longer); a checkpoint every 500
# steps, a snapshot every 50 rows.
sample: {nx: 2, ny: 2, nz: 2, spacing: 1.02}
grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}
bond_strength: {scheme: flaws, normal_strength: 3, shear_strength: 3}
lab: {measure_every: 20, servo_v_max: 1.0, checkpoint_every: 500, snapshot_every: 50}
stages:
  - {type: isotropic, name: pack, pressure: 2.0e+6, rate: 2.0e+11}
  - {type: isotropic, name: load, pressure: 8.0e+6, rate: 2.0e+11}
  - type: fan
    name: two
    strain_rate: 50
    stop: {breakage_increment: 0.02, axial_strain: 0.03}
    probes:
      - {name: a, dp: 1, dq: 0}
      - {name: g, dp: 0, dq: 1}
