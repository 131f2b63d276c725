# Homogeneous specimen (smooth platens) sheared at constant mean stress p = 20 MPa (the seed
# paper's path g), OCR 2: the FE counterpart of element_constant_p.yaml. The lateral pressure
# on y1 and z1 is an unknown of the FE Newton (a control), chosen so that the volume-averaged
# p stays at its initial value while the axial platen x1 is displaced. With pc = 2 p0 the path
# meets the yield ellipse at its crest, on the critical state line q = M p: elastic to
# q = 25 MPa, then a plateau. Axial direction x.
#   clastic fem specimen_constant_p.yaml
mesh: {dim: 3, degree: 1, nx: 2, ny: 2, nz: 2}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, elasticity: constant_poisson, nu: 0.25}
integrator: {scheme: implicit}
initial_stress: {kind: isotropic, p0: 20.0e6, ocr: 2.0, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.005, load_step_max: 0.005, growth: 1}
output: {directory: out, basename: specimen_constant_p, monitor_face: x1}
boundary:
  - {face: x0, kind: displacement, component: x}
  - {face: y0, kind: displacement, component: y}
  - {face: z0, kind: displacement, component: z}
  - {face: x1, kind: displacement, component: x, rate: -0.15}   # eps_a = 0.15 at t = 1
controls:
  - {faces: [y1, z1], hold: p, pressure0: 20.0e6}               # p held at p0
