# Gravity deposition: 300 balls generated at random in a box fall onto a floor between four
# side walls and come to rest under local damping.  clastic dem run examples/dem/deposition.yaml
particles:
  lo: [0, 0, 0]
  hi: [0.02, 0.02, 0.06]
  density: 2650
  generate: {n: 300, radius_min: 0.0008, radius_max: 0.001, seed: 7}
contact: {kn: 1.0e4, ks: 1.0e4, friction: 0.5}
walls:
  - {point: [0, 0, 0], normal: [0, 0, 1], kn: 1.0e4, ks: 1.0e4, friction: 0.5}
  - {point: [0, 0, 0], normal: [1, 0, 0], kn: 1.0e4}
  - {point: [0.02, 0, 0], normal: [-1, 0, 0], kn: 1.0e4}
  - {point: [0, 0, 0], normal: [0, 1, 0], kn: 1.0e4}
  - {point: [0, 0.02, 0], normal: [0, -1, 0], kn: 1.0e4}
gravity: {gz: -9.81}
damping: {alpha: 0.3}
time: {dt_safety: 0.5}
run: {steps: 20000, measure_every: 500, snapshot_every: 5000, checkpoint_every: 5000}
