# The virtual VN-100: device model, noise model, offline sessions (core only, no Qt).
imuwb_add_test(NAME test_sim
  SOURCES test_device_commands.cpp test_device_output.cpp test_noise_generator.cpp
          test_offline_session.cpp
  LIBS imuwb_sim imuwb_analysis imuwb_session
  LABEL sim)

# The noise-model test: 8 h at 50 Hz through the device and the analysis engine.
imuwb_add_test(NAME test_sim_noise_recovery
  SOURCES test_noise_recovery.cpp
  LIBS imuwb_sim imuwb_noise
  LABEL sim
  TIMEOUT 300)

# The device on real pseudo-terminals, run by its own thread.
imuwb_add_test(NAME test_sim_pty
  SOURCES test_pty_device.cpp
  LIBS imuwb_sim imuwb_protocol
  LABEL threads
  TIMEOUT 120)

# `imuwb simulate` in-process (offline sessions and the live pseudo-terminal, a thread).
imuwb_add_test(NAME test_sim_cli
  SOURCES test_cmd_simulate.cpp
  LIBS imuwb_cli
  LABEL threads
  TIMEOUT 120)
