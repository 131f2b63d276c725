# Periodic compression: a loose gas of 400 frictional balls in a fully periodic cell, compressed
# isotropically at a constant strain rate (no walls, no gravity: an RVE).
#   clastic dem run examples/dem/periodic_compression.yaml
particles:
  lo: [0, 0, 0]
  hi: [0.03, 0.03, 0.03]
  generate: {n: 400, radius_min: 0.0009, radius_max: 0.0011, seed: 3}
contact: {kn: 1.0e5, ks: 1.0e5, friction: 0.3}
periodic: {rate_x: -5.0, rate_y: -5.0, rate_z: -5.0}
damping: {alpha: 0.7}
time: {dt_safety: 0.5}
run: {steps: 20000, measure_every: 500, checkpoint_every: 5000}
