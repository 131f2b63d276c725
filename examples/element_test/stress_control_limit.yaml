# A stress-controlled drained triaxial stage asked for more deviator than MCC can carry
# (q_cs = 3 M p0 / (3 - M) = 21.4 MPa from p0 = 10 MPa): the stage stops with status STALLED
# and a message near the critical state, and the run exits with code 1 after writing the
# record. Drive such a stage with `until: eps_a` to approach the critical state instead.
material:
  M: 1.25
  lambda: 0.2
  kappa: 0.02
initial:
  p0: 10.0e6
  e0: 0.8
stages:
  - {type: drained_triaxial, until: q, value: 25.0e6, increments: 200}
