# Accuracy-cost study (docs/lab-accuracy-cost.md): load to 40 MPa and unload to OCR 2 from the
# packed sample of accuracy_pack.yaml; damping and dt_safety beside the file replace the saved
# settings (examples/lab_accuracy_cost.py varies them).
#   clastic lab examples/soil/accuracy_from_pack.yaml -o from_pack.h5
sample: {file: accuracy_packed.h5, damping: 0.7, dt_safety: 0.8}
lab: {measure_every: 20, servo_v_max: 1.0}
stages:
  - {type: isotropic, name: load, pressure: 4.0e+7, rate: 2.0e+11}
  - {type: isotropic, name: unload, ocr: 2, rate: 2.0e+11}
