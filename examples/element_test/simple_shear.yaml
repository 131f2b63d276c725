# Full-tensor mode: simple shear (gamma_xy, normal x) at constant normal stress, then a mixed
# stage with all six Voigt components controlled (the normal stress held, the rest strains).
material:
  M: 1.25
  lambda: 0.2
  kappa: 0.02
  elasticity: constant_shear
  G: 50.0e6
initial:
  p0: 10.0e6
  ocr: 1.2
  e0: 0.7
stages:
  - {type: simple_shear, gamma: 0.2, normal: constant_stress, increments: 2000}
  - type: mixed
    control: [stress, strain, strain, strain, strain, strain]
    change: [0, 0, 0, 0, 0, -0.05]
    increments: 500
