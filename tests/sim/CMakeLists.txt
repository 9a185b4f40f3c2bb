# The virtual VN-100: device model, noise model, offline sessions (core only, no Qt); then the
# pseudo-terminal device and `imuwb simulate` (worker threads: label threads).
imuwb_add_test(NAME test_sim
  SOURCES test_device_commands.cpp test_device_compensation.cpp test_device_output.cpp test_noise_generator.cpp
          test_offline_session.cpp test_noise_recovery.cpp
  LIBS imuwb_sim imuwb_analysis imuwb_session imuwb_noise
  LABEL sim
  TIMEOUT 300)
imuwb_add_test(NAME test_sim_threads
  SOURCES test_pty_device.cpp test_cmd_simulate.cpp
  LIBS imuwb_cli imuwb_sim imuwb_protocol
  LABEL threads
  TIMEOUT 120)
