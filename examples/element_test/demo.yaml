# clastic element-test demo: a crushable sand at MPa pressures (docs/element-test.md).
# Normally consolidated at 5 MPa, compressed isotropically to 40 MPa and unloaded to 20 MPa
# (OCR 2, as the DEM samples of the seed paper), then probed: drained triaxial compression
# through yield towards the critical state, unloading of the deviator, and an undrained probe of
# the now heavily overconsolidated sample.
material:
  M: 1.25          # phi_cs about 31 deg (seed paper, path g)
  lambda: 0.2
  kappa: 0.02
  elasticity: constant_poisson
  nu: 0.25
integrator:
  scheme: implicit
initial:
  p0: 5.0e6
  ocr: 1.0
  e0: 0.85
stages:
  - {type: isotropic, until: p, value: 40.0e6, increments: 100}
  - {type: isotropic, until: p, value: 20.0e6, increments: 50}
  - {type: drained_triaxial, until: eps_a, value: 0.15, increments: 300}
  - {type: drained_triaxial, until: q, value: 0.0, increments: 50}
  - {type: undrained_triaxial, until: eps_a, value: 0.10, increments: 300}
