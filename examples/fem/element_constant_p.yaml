# Material-point reference of specimen_constant_p.yaml: clastic element-test element_constant_p.yaml
material: {M: 1.25, lambda: 0.2, kappa: 0.02, elasticity: constant_poisson, nu: 0.25}
integrator: {scheme: implicit}
initial: {p0: 20.0e6, ocr: 2.0, e0: 0.6}
stages:
  - {type: constant_p, until: eps_a, value: 0.15, increments: 200}
