# clastic_calibration: fits MCC parameters to DEM records with NLopt (not yet started).
