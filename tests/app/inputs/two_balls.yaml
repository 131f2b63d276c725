# Two balls at rest in an open box, with snapshots (tests of output paths in tests/app).
particles:
  lo: [0, 0, 0]
  hi: [0.01, 0.01, 0.01]
  balls:
    - [0.002, 0.005, 0.005, 0.001]
    - [0.006, 0.005, 0.005, 0.001]
contact: {kn: 1.0e4}
run: {steps: 10, measure_every: 5, snapshot_every: 5}
