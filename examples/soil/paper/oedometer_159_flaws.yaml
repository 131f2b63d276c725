# Paper scale, 1D compression (seed paper section 4, Figs. 3-4; docs/soil-paper.md): the
# 159-grain sample (flaws bonds) in its e0 box; lateral walls and the bottom fixed, the top
# wall strain-controlled to 30 % engineering strain (natural 0.357). The paper's rate is "very
# slow": 100 /s keeps the inertial number below 1e-3 once the sample carries more than about
# 2.5 MPa (I = rate D sqrt(rho / p), docs/lab-tests.md); the record's inertial_number column
# shows it. Checkpoints every 10 minutes (--resume continues a killed run).
#   clastic prepare prepare_159.yaml
#   clastic lab oedometer_159_flaws.yaml -o oedometer_159_flaws.h5
sample: {file: prepare_159.sample}
bond_strength: {scheme: flaws, normal_strength: 2.1, shear_strength: 2.1}
lab: {measure_every: 200, checkpoint_minutes: 10}
stages:
  - type: oedometer
    name: 1d
    strain_rate: 100
    stop: {axial_strain: 0.357}
