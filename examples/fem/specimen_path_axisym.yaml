# Axisymmetric cylinder (r-z, radius 1, half height 1 above the symmetry plane y0), smooth
# platens, along the straight drained path dq/dp = 1.5 from p0 = 20 MPa, OCR 2: the lateral
# pressure on the mantle x1 is the Newton unknown holding q - 1.5 p at its initial value; the
# axial platen y1 is displaced. FE counterpart of element_path.yaml (axial y here, x there).
#   clastic fem specimen_path_axisym.yaml
mesh: {dim: 2, axisymmetric: true, degree: 2, nx: 2, ny: 2}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, elasticity: constant_poisson, nu: 0.25}
integrator: {scheme: implicit}
initial_stress: {kind: isotropic, p0: 20.0e6, ocr: 2.0, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.005, load_step_max: 0.005, growth: 1}
output: {directory: out, basename: specimen_path_axisym, monitor_face: y1}
boundary:
  - {face: x0, kind: displacement, component: x}                # the axis: u_r = 0
  - {face: y0, kind: displacement, component: y}                # mid-height symmetry
  - {face: y1, kind: displacement, component: y, rate: -0.15}   # eps_a = 0.15 at t = 1
controls:
  - {faces: [x1], hold: path, slope: 1.5, axial: y, pressure0: 20.0e6}
