# Calibration outputs (Kalibr, OpenVINS, VINS-Fusion, JSON) from an analysis, the magnetometer
# fits, and `imuwb calibrate`: one executable, compiled in unity batches.
imuwb_add_test(NAME test_calib
  SOURCES test_calib.cpp test_magnetometer.cpp test_calib_cli.cpp
  LIBS imuwb_cli imuwb_calib imuwb_io
  LABEL calib
  TIMEOUT 300)
