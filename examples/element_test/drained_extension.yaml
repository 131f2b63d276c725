# Drained triaxial extension at constant cell pressure (axial unloading) from OCR 2, driven by
# axial strain; then a straight drained path dq/dp = 1.5 in compression from where it ended.
material:
  M: 1.25
  lambda: 0.2
  kappa: 0.02
initial:
  p0: 20.0e6
  ocr: 2.0
  e0: 0.5
stages:
  - {type: drained_triaxial, until: eps_a, value: -0.05, increments: 500}
  - {type: drained_triaxial, until: q, value: 0.0, increments: 100}
  - {type: stress_path, slope: 1.5, until: eta, value: 1.1, increments: 1000}
