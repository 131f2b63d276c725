# Undrained triaxial compression of a lightly overconsolidated sample (OCR 1.5 after unloading
# from 30 MPa), strain-controlled out to the critical state: p' falls to p'_f, u builds up.
# Closed form: Muir Wood (1990) sec. 6.3; docs/element-test.md.
material:
  M: 1.25
  lambda: 0.2
  kappa: 0.02
  nu: 0.25
initial:
  p0: 30.0e6
  ocr: 1.0
  e0: 0.6
stages:
  - {type: isotropic, until: p, value: 20.0e6, increments: 50}
  - {type: undrained_triaxial, until: eps_a, value: 0.03, increments: 3000}
  - {type: undrained_triaxial, until: eps_a, value: 0.12, increments: 1000}
