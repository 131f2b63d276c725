# Paper scale, isotropic compression, Test 1 (identical bonds; seed paper section 5, Fig. 5;
# docs/soil-paper.md): six servo walls from the e0 box to 40 MPa, then unloading to 20 MPa
# (OCR 2). Ramp 2e11 Pa/s: within 1 % of a rate 16 times slower on the small sample of
# docs/lab-accuracy-cost.md. Checkpoints every 10 minutes.
#   clastic prepare prepare_389.yaml
#   clastic lab isotropic_389_identical.yaml -o isotropic_389_identical.h5
sample: {file: prepare_389.sample}
bond_strength: {scheme: constant, normal_strength: 2.1, shear_strength: 2.1}
lab: {measure_every: 200, checkpoint_minutes: 10}
stages:
  - {type: isotropic, name: load, pressure: 4.0e+7, rate: 2.0e+11, unbalanced: 1.0e-2}
  - {type: isotropic, name: unload, ocr: 2, rate: 2.0e+11, unbalanced: 1.0e-2}
