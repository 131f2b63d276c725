# The tiny study of the study tests (tests/study/test_study_cycle.py): 8 crushable grains,
# isotropic loading and unloading, a fan of two probes, MCC fitted with two starts, probe g on
# the deal.II specimen. Checkpoints every 400 steps so that a killed study resumes.
study: {name: tiny, jobs: 2, checkpoint_every: 400}
sample:
  prepare:
    grain: {lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}
    bond_strength: {scheme: flaws, normal_strength: 5, shear_strength: 5}
    sample: {n_grains: 8, e0: 0.5, initial_stress: 0, expansion_steps: 1000, relax_steps: 2000}
lab:
  isotropic:
    lab: {measure_every: 20, servo_v_max: 1.0}
    stages:
      - {type: isotropic, name: pack, pressure: 2.0e+6, rate: 2.0e+11}
      - {type: isotropic, name: load, pressure: 6.0e+6, rate: 2.0e+11}
      - {type: isotropic, name: unload, ocr: 2, rate: 2.0e+11}
      - type: fan
        name: probes
        strain_rate: 50
        rate: 1.0e+11
        stop: {breakage_increment: 0.02, wall_contact_lost: true, axial_strain: 0.02}
        probes:
          - {name: a, dp: 1, dq: 0}
          - {name: g, dp: 0, dq: 1}
calibration:
  mcc:
    material: {model: mcc, M: 1.2, lambda: 0.1, kappa: 0.02, nu: 0.25}
    free:
      - {name: lambda, lo: 0.005, hi: 1.0}
      - {name: kappa, fraction_of: lambda, lo: 0.01, hi: 0.9}
      - {name: M, lo: 0.3, hi: 2.5}
    data:
      - {run: isotropic, stages: [load, unload], probes: [a, g]}
    optimiser: {starts: 2, seed: 1, threads: 1, global_check: false, profiles: false}
comparison:
  specimen: {paths: [isotropic/g], increments: 20}
