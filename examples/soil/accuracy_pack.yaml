# Accuracy-cost study (docs/lab-accuracy-cost.md): the pack stage of accuracy_base.yaml alone,
# saved as a sample so that every damping / dt_safety setting starts from the same state:
#   clastic lab examples/soil/accuracy_pack.yaml -o pack.h5 --save-sample accuracy_packed.h5
sample: {nx: 3, ny: 3, nz: 3, spacing: 1.02, damping: 0.7, dt_safety: 0.8}
grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}
bond_strength: {scheme: flaws, normal_strength: 5, shear_strength: 5}
lab: {measure_every: 20, servo_v_max: 1.0}
stages:
  - {type: isotropic, name: pack, pressure: 2.0e+6, rate: 2.0e+11}
