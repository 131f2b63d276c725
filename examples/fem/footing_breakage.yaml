# The strip footing of footing.yaml on breakage Cam Clay (docs/constitutive.md), at the MPa
# pressures where the grains crush (a 2 MPa surcharge instead of 20 kPa): the same crushable
# sand, its grains crushing as pc grows (B a Weibull law of pc with the defaults of the
# seed paper's Test 3: 13, 21, 30 % of bonds broken at 10, 20, 40 MPa), and a yield ellipse
# flatter than the critical state (M_yield 1.0 against M 1.25, as the DEM's breakage contours
# are; non-associated flow). The record's final/breakage and the VTU field "breakage" show
# where the grains crush under the footing.
#   clastic fem footing_breakage.yaml
#   clastic-plot fem out/footing_breakage.h5 -o footing_breakage.png
mesh: {dim: 2, degree: 2, shape: footing, lx: 8, ly: 6, nx: 16, ny: 12, footing_half_width: 1.0}
material: {model: breakage_cam_clay, M: 1.25, M_yield: 1.0, lambda: 0.2, kappa: 0.02, elasticity: constant_poisson, nu: 0.25}
integrator: {scheme: implicit}
initial_stress: {kind: geostatic, unit_weight: 1.0e4, surcharge: 2.0e6, k0: 0.5, ocr: 1.5, e0: 0.6}
loading: {load_factor_end: 1, load_step: 0.02, load_step_max: 0.05, load_step_min: 1.0e-5}
solver: {tolerance: 1.0e-9}
output: {directory: out, basename: footing_breakage, monitor_face: footing, vtu_every: 10}
boundary:
  - {face: x0, kind: displacement, component: x}     # symmetry
  - {face: x1, kind: displacement, component: x}     # far side: smooth rigid wall
  - {face: y0, kind: displacement, component: x}     # rough rigid base
  - {face: y0, kind: displacement, component: y}
  - {face: surface, kind: pressure, value: 2.0e6}    # the surcharge beside the footing
  - {face: footing, kind: displacement, component: x}                # rough footing
  - {face: footing, kind: displacement, component: y, rate: -0.2}    # settlement 0.2 m at t = 1
