# `clastic fem` on a run that cannot go on (test fem.cli_failure_exit_code): heavily
# overconsolidated MCC (OCR 10, dry side) under a rising axial stress; past the drained peak no
# equilibrium exists, the step is cut below load_step_min, the last converged state is written and
# the command exits with code 1 and a message.
mesh: {dim: 3, degree: 1, nx: 2, ny: 2, nz: 2}
material: {model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}
initial_stress: {kind: isotropic, p0: 1.0e5, ocr: 10, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.1, load_step_max: 0.1, load_step_min: 1.0e-3}
output: {directory: cli_softening_out, basename: softening}
boundary:
  - {face: x0, kind: displacement, component: x}
  - {face: y0, kind: displacement, component: y}
  - {face: z0, kind: displacement, component: z}
  - {face: x1, kind: pressure, value: 1.0e5, rate: 8.0e5}
  - {face: y1, kind: pressure, value: 1.0e5}
  - {face: z1, kind: pressure, value: 1.0e5}
