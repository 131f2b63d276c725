# Material-point reference of specimen_drained.yaml: clastic element-test element_drained.yaml
material: {M: 1.25, lambda: 0.2, kappa: 0.02, elasticity: constant_poisson, nu: 0.25}
integrator: {scheme: implicit}
initial: {p0: 20.0e6, ocr: 2.0, e0: 0.6}
stages:
  - {type: drained_triaxial, until: eps_a, value: 0.15, increments: 200}
