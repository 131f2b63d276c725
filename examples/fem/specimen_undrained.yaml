# Homogeneous specimen (smooth platens), undrained triaxial compression: constant volume imposed
# by the platens (e_r = -e_a / 2), the FE counterpart of element_undrained.yaml.
#   clastic fem specimen_undrained.yaml
mesh: {dim: 3, degree: 1, nx: 2, ny: 2, nz: 2}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, elasticity: constant_poisson, nu: 0.25}
integrator: {scheme: implicit}
initial_stress: {kind: isotropic, p0: 20.0e6, ocr: 2.0, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.005, load_step_max: 0.005, growth: 1}
output: {directory: out, basename: specimen_undrained, monitor_face: x1}
boundary:
  - {face: x0, kind: displacement, component: x}
  - {face: y0, kind: displacement, component: y}
  - {face: z0, kind: displacement, component: z}
  - {face: x1, kind: displacement, component: x, rate: -0.10}   # eps_a = 0.10 at t = 1
  - {face: y1, kind: displacement, component: y, rate: 0.05}
  - {face: z1, kind: displacement, component: z, rate: 0.05}
