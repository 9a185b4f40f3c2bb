# The serial link (imuwb_link). Everything that runs a Link or a PtyDevice has a worker thread,
# so it is labelled `threads` (the tsan preset runs that label). One executable for the area
# (CTest still runs each test in its own process), compiled in unity batches. test_link_kill
# starts the built `imuwb record` and kills it (found through binary_dir()); test_link_stream_only
# drives a pseudo-terminal writer that never reads (the course's VN-100 emulator).
imuwb_add_test(NAME test_link QT
  SOURCES test_ring.cpp test_port_errors.cpp test_link_sim.cpp test_link_pty.cpp
          test_link_faults.cpp test_link_protocol_control.cpp test_link_stream_only.cpp
          test_link_kill.cpp test_serial_transport.cpp tsan_suppressions.cpp
  LIBS imuwb_link imuwb_sim
  LABEL threads
  TIMEOUT 120)
# test_serial_transport drives the private transport (core/src/link/transport.hpp) directly.
target_include_directories(test_link PRIVATE ${PROJECT_SOURCE_DIR}/core/src/link)
if(TARGET imuwb)
  add_dependencies(test_link imuwb)
endif()
