# Paper scale, isotropic compression, Test 3 (flawed bonds) alone: the first two stages of
# fan_389_flaws.yaml (bitwise the same state at 20 MPa), for its numbers without the probes
# (seed paper section 5, Fig. 5: 31 % of the bonds broken after 40 -> 20 MPa; docs/soil-paper.md).
#   clastic prepare prepare_389.yaml
#   clastic lab isotropic_389_flaws.yaml -o isotropic_389_flaws.h5
sample: {file: prepare_389.sample}
bond_strength: {scheme: flaws, normal_strength: 2.1, shear_strength: 2.1}
lab: {measure_every: 200, checkpoint_minutes: 10}
stages:
  - {type: isotropic, name: load, pressure: 4.0e+7, rate: 2.0e+11, unbalanced: 1.0e-2}
  - {type: isotropic, name: unload, ocr: 2, rate: 2.0e+11, unbalanced: 1.0e-2}
