# An output folder no process can create (/dev/null is a file; test fem.cli_unwritable_output):
# an I/O error naming the folder before the run, not a deal.II exception with a stack dump.
mesh: {dim: 3, degree: 1, nx: 1, ny: 1, nz: 1}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}
initial_stress: {kind: isotropic, p0: 1.0e5, ocr: 1.5, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.5, load_step_max: 0.5}
output: {directory: /dev/null/fem_out, basename: unwritable}
boundary:
  - {face: x0, kind: displacement, component: x}
  - {face: y0, kind: displacement, component: y}
  - {face: z0, kind: displacement, component: z}
  - {face: z1, kind: pressure, value: 1.0e5}
