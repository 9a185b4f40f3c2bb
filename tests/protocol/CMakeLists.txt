# The VN-100 protocol (imuwb_protocol) and `imuwb framer`: one executable, compiled in unity
# batches (the files listed last hold names that clash within a batch: compiled on their own).
imuwb_add_test(NAME test_protocol
  SOURCES test_checksum.cpp test_sample.cpp test_ascii.cpp test_ascii_number.cpp
          test_commands.cpp test_registers.cpp test_framer.cpp test_real_captures.cpp
          test_framer_cli.cpp test_compensation.cpp test_binary.cpp test_framer_properties.cpp test_capture_summary.cpp
  LIBS imuwb_cli imuwb_protocol
  LABEL protocol)
set_source_files_properties(test_binary.cpp test_framer_properties.cpp test_capture_summary.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
