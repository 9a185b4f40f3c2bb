# Calibration outputs (Kalibr, OpenVINS, VINS-Fusion, JSON) from an analysis, the magnetometer
# fits, and `imuwb calibrate`: one executable, compiled in unity batches.
find_package(ZLIB REQUIRED)  # the imu_tk demo data are gzipped (tests/data/imu_tk)
imuwb_add_test(NAME test_calib
  SOURCES test_calib.cpp test_magnetometer.cpp test_calib_cli.cpp test_registers.cpp test_temperature.cpp test_calib_temp_cli.cpp test_imu_static.cpp test_calib_imu_cli.cpp
  LIBS imuwb_cli imuwb_calib imuwb_io ZLIB::ZLIB
  LABEL calib
  TIMEOUT 300)
# The whole calibration loop against a virtual VN-100 on a pseudo-terminal (a Link thread: label
# threads, so that the ThreadSanitizer run has it too).
imuwb_add_test(NAME test_calib_loop
  SOURCES test_calib_loop.cpp
  LIBS imuwb_cli imuwb_calib imuwb_sim
  LABEL threads
  TIMEOUT 180)
