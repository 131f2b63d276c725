# Bonded pair pulled apart: two touching balls joined by a PFC contact bond, moving apart at
# 0.01 m/s each. The bond carries tension until F_n reaches the tensile strength (0.01 N; the pair reaches 0.015 N at most: v_rel sqrt(m_eff kn)), then
# breaks (an event in /breaks of the record) and the balls fly apart freely.
#   clastic dem run examples/dem/bonded_pair.yaml
particles:
  density: 2650
  lo: [-0.01, -0.01, -0.01]
  hi: [0.01, 0.01, 0.01]
  balls:
    - [-0.001, 0, 0, 0.001, -0.01, 0, 0]
    - [0.001, 0, 0, 0.001, 0.01, 0, 0]
contact: {kn: 1.0e5, ks: 1.0e5, friction: 0.5}
bonds: {kn: 1.0e5, ks: 1.0e5, normal_strength: 0.01, shear_strength: 0.01}
time: {dt: 1.0e-6}
run: {steps: 20000, measure_every: 100}
