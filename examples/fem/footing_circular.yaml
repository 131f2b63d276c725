# Rough rigid circular footing (radius 1 m, B = 2 m) on a 6 m layer of crushable sand, the
# axisymmetric counterpart of footing.yaml (x = r, the axis at x0; same material, initial
# stress and settlement 0.2 m = 0.1 B). The load is the total force on the footing [N].
#   clastic fem footing_circular.yaml
mesh: {dim: 2, axisymmetric: true, degree: 2, shape: footing, lx: 8, ly: 6, nx: 16, ny: 12,
       footing_half_width: 1.0}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, elasticity: constant_poisson, nu: 0.25}
integrator: {scheme: implicit}
initial_stress: {kind: geostatic, unit_weight: 1.0e4, surcharge: 2.0e4, k0: 0.5, ocr: 1.5, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.02, load_step_max: 0.05, load_step_min: 1.0e-5}
solver: {tolerance: 1.0e-9}
output: {directory: out, basename: footing_circular, monitor_face: footing, vtu_every: 10}
boundary:
  - {face: x0, kind: displacement, component: x}     # the axis: u_r = 0
  - {face: x1, kind: displacement, component: x}     # far side: smooth rigid wall
  - {face: y0, kind: displacement, component: x}     # rough rigid base
  - {face: y0, kind: displacement, component: y}
  - {face: surface, kind: pressure, value: 2.0e4}    # the surcharge beside the footing
  - {face: footing, kind: displacement, component: x}                # rough footing
  - {face: footing, kind: displacement, component: y, rate: -0.2}    # settlement 0.2 m at t = 1
