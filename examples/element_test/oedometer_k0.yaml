# One-dimensional compression from an isotropic state to 40 MPa and unloading to 10 MPa:
# K0 = sigma_r / sigma_a tends to MCC's normal-compression value (about 0.64 here), above the
# DEM's 0.5 (seed paper section 4; docs/element-test.md, "K0 of normal compression").
material:
  M: 1.25
  lambda: 0.2
  kappa: 0.02
  nu: 0.25
initial:
  p0: 1.0e6
  e0: 0.9
stages:
  - {type: oedometric, until: sigma_a, value: 40.0e6, increments: 2000}
  - {type: oedometric, until: sigma_a, value: 10.0e6, increments: 500}
