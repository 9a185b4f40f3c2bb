# Calibration outputs (Kalibr, OpenVINS, VINS-Fusion, JSON) from an analysis.
imuwb_add_test(NAME test_calib
  SOURCES test_calib.cpp
  LIBS imuwb_calib
  LABEL calib
  TIMEOUT 300)
# `imuwb export` in-process.
imuwb_add_test(NAME test_calib_cli
  SOURCES test_calib_cli.cpp
  LIBS imuwb_cli
  LABEL calib
  TIMEOUT 300)
# Magnetometer hard and soft iron: a published known answer, synthetic and shared drives.
imuwb_add_test(NAME test_calib_magnetometer
  SOURCES test_magnetometer.cpp
  LIBS imuwb_calib imuwb_io
  LABEL calib)
