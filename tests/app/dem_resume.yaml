# Scene of the test app.dem_resume_bitwise: 150 frictional balls in a periodic cell, bonded to
# their near neighbours, compressed until bonds break (tensile and shear), with local damping:
# every history a checkpoint must carry (contact shear, bond shear, alive flags, cell, series).
particles:
  lo: [0, 0, 0]
  hi: [0.0125, 0.0125, 0.0125]
  generate: {n: 150, radius_min: 0.0009, radius_max: 0.0011, seed: 5}
contact: {kn: 1.0e5, ks: 1.0e5, friction: 0.3}
bonds: {kn: 1.0e5, ks: 1.0e5, normal_strength: 0.5, shear_strength: 0.5, gap: 0.0004}
periodic: {rate_x: -60.0, rate_y: -60.0, rate_z: -60.0}
damping: {alpha: 0.7}
time: {dt_safety: 0.5}
run: {steps: 3000, measure_every: 100, checkpoint_every: 1000}
