# Breakage Cam Clay (docs/constitutive.md) along the seed paper's protocol: isotropic loading of
# the crushable sand to 40 MPa and unloading to 20 MPa (OCR 2, the breakage a Weibull law of pc
# with the defaults of the DEM's Test 3: 30 % of bonds broken at 40 MPa), then a drained triaxial
# probe that yields again and crushes further. The yield ellipse is flatter than the critical
# state (M_yield 0.95, the DEM's breakage contours; M 1.25 from the constant-p plateau), so the
# flow is non-associated. Compression is straight in ln e - ln p (slopes read off the DEM's Test 3
# between 0.1 and 10 MPa and on its unloading, docs/constitutive.md): v - ln p with a constant
# lambda would close the voids (e < 0) long before 40 MPa from a loose start.
#   clastic element-test breakage_probes.yaml --plot breakage_probes.png
material:
  model: breakage_cam_clay
  M: 1.25
  M_yield: 0.95
  compression: ln_e_ln_p
  lambda_e: 0.15
  kappa_e: 0.05
  nu: 0.25
initial:
  p0: 1.0e5
  e0: 0.45
stages:
  - {type: isotropic, until: p, value: 40.0e6, increments: 200}
  - {type: isotropic, until: p, value: 20.0e6, increments: 50}
  - {type: drained_triaxial, until: eps_a, value: 0.2, increments: 400}
