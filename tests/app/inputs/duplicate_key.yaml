# A scene with contact.kn given twice (test app.yaml_duplicate_key): yaml-cpp keeps the first.
particles:
  lo: [0, 0, 0]
  hi: [0.01, 0.01, 0.01]
  balls:
    - [0.002, 0.005, 0.005, 0.001]
contact:
  kn: 1.0e4
  kn: 1.0e6
run: {steps: 10}
