# Two balls at rest in an open box, a checkpoint at step 10 of 20 (test app.dem_checkpoint_flipped_byte).
particles:
  lo: [0, 0, 0]
  hi: [0.01, 0.01, 0.01]
  balls:
    - [0.002, 0.005, 0.005, 0.001]
    - [0.006, 0.005, 0.005, 0.001]
contact: {kn: 1.0e4}
run: {steps: 20, measure_every: 5, checkpoint_every: 10}
