# The serial link (imuwb_link). Everything that runs a Link or a PtyDevice has a worker thread,
# so it is labelled `threads` (the tsan preset runs that label).
imuwb_add_test(NAME test_link_ring SOURCES test_ring.cpp tsan_suppressions.cpp LIBS imuwb_link LABEL threads)
imuwb_add_test(NAME test_link_port_errors QT SOURCES test_port_errors.cpp tsan_suppressions.cpp LIBS imuwb_link
  LABEL threads)
imuwb_add_test(NAME test_link_sim QT SOURCES test_link_sim.cpp tsan_suppressions.cpp LIBS imuwb_link LABEL threads)
imuwb_add_test(NAME test_link_pty QT SOURCES test_link_pty.cpp tsan_suppressions.cpp LIBS imuwb_link imuwb_sim
  LABEL threads TIMEOUT 60)
imuwb_add_test(NAME test_link_faults QT SOURCES test_link_faults.cpp tsan_suppressions.cpp LIBS imuwb_link imuwb_sim
  LABEL threads TIMEOUT 60)
imuwb_add_test(NAME test_link_protocol_control QT SOURCES test_link_protocol_control.cpp
  tsan_suppressions.cpp LIBS imuwb_link imuwb_sim LABEL threads TIMEOUT 60)
# A pseudo-terminal writer that never reads (the course's VN-100 emulator): recorded verbatim.
imuwb_add_test(NAME test_link_stream_only QT SOURCES test_link_stream_only.cpp tsan_suppressions.cpp
  LIBS imuwb_link LABEL threads TIMEOUT 60)
# Starts the built `imuwb record` and kills it (the binary is found through binary_dir()).
imuwb_add_test(NAME test_link_kill QT SOURCES test_link_kill.cpp tsan_suppressions.cpp LIBS imuwb_link imuwb_sim
  LABEL threads TIMEOUT 60)
if(TARGET imuwb)
  add_dependencies(test_link_kill imuwb)
endif()
