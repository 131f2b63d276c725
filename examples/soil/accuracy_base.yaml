# Accuracy-cost study (docs/lab-accuracy-cost.md): the grid sample of lab_grid_demo.yaml
# (27 grains of 13 balls, flaw bonds 5 N) packed to 2 MPa, loaded isotropically to 40 MPa and
# unloaded to OCR 2. examples/lab_accuracy_cost.py varies the load/unload `rate`, `damping` and
# `dt_safety` of this file; as written it is the default setting.
#   clastic lab examples/soil/accuracy_base.yaml -o accuracy_base.h5
sample: {nx: 3, ny: 3, nz: 3, spacing: 1.02, damping: 0.7, dt_safety: 0.8}
grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}
bond_strength: {scheme: flaws, normal_strength: 5, shear_strength: 5}
lab: {measure_every: 20, servo_v_max: 1.0}
stages:
  - {type: isotropic, name: pack, pressure: 2.0e+6, rate: 2.0e+11}
  - {type: isotropic, name: load, pressure: 4.0e+7, rate: 2.0e+11}
  - {type: isotropic, name: unload, ocr: 2, rate: 2.0e+11}
