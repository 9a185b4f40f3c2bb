imuwb_add_test(NAME test_protocol
  SOURCES test_checksum.cpp test_sample.cpp
  LIBS imuwb_protocol
  LABEL protocol)

imuwb_add_test(NAME test_protocol_messages
  SOURCES test_ascii.cpp test_ascii_number.cpp test_commands.cpp test_registers.cpp
          test_binary.cpp
  LIBS imuwb_protocol
  LABEL protocol)

# framer: stream framing, binary layout, capture summaries (core only).
imuwb_add_test(NAME test_protocol_framer
  SOURCES test_framer.cpp test_framer_properties.cpp test_real_captures.cpp
          test_capture_summary.cpp
  LIBS imuwb_protocol
  LABEL protocol)

# framer: `imuwb info` run in-process.
imuwb_add_test(NAME test_protocol_framer_cli
  SOURCES test_framer_cli.cpp
  LIBS imuwb_cli
  LABEL protocol)

# These files keep helpers of the same names as their neighbours' in their anonymous namespaces:
# each is its own translation unit in a unity build (cmake/ImuwbPch.cmake).
set_source_files_properties(test_binary.cpp test_framer_properties.cpp test_capture_summary.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
