# Paper scale, path h again at a tenth of the fan's stress rate (1e10 Pa/s instead of 1e11):
# in fan_389_flaws.yaml path h left its straight line at p = 12 MPa, q = 7 MPa (q/p 0.6) with
# the inertial number rising past 1e-3, and peaked at q = 10.5 MPa: the walls lagged the
# targets. Same sample, bonds and Test 3 stages (bitwise the fan's state at 20 MPa), then h
# alone (docs/soil-paper.md, Probes).
#   clastic prepare prepare_389.yaml
#   clastic lab fan_389_h_slow.yaml -o fan_389_h_slow.h5
sample: {file: prepare_389.sample}
bond_strength: {scheme: flaws, normal_strength: 2.1, shear_strength: 2.1}
lab: {measure_every: 200, checkpoint_minutes: 10}
stages:
  - {type: isotropic, name: load, pressure: 4.0e+7, rate: 2.0e+11, unbalanced: 1.0e-2}
  - {type: isotropic, name: unload, ocr: 2, rate: 2.0e+11, unbalanced: 1.0e-2}
  - type: fan
    name: h-slow
    control: auto
    strain_rate: 100
    rate: 1.0e+10
    stop: {breakage_increment: 0.10, breakage_count: intact, wall_contact_lost: true,
           axial_strain: 0.3}
    probes:
      - {name: h, dp: -1, dq: 1}
