# Sessions (imuwb_session): builder, format, raw logs, CSV, crash safety; one executable for the
# single-threaded ones, compiled in unity batches. test_kill starts session_writer_helper and
# kills it; the writer's threads have their own (label threads).
add_executable(session_writer_helper writer_helper.cpp)
target_link_libraries(session_writer_helper PRIVATE imuwb_session imuwb_warnings)
imuwb_add_test(NAME test_session
  SOURCES test_builder.cpp test_column.cpp test_rate.cpp test_format.cpp test_raw.cpp test_csv.cpp
          test_csv_stream.cpp test_kill.cpp test_resume.cpp test_warnings.cpp test_spill.cpp
  LIBS imuwb_session
  LABEL session)
add_dependencies(test_session session_writer_helper)
# GCC 12 reports a 63-byte std::string copy in test_format.cpp's header() as reading 16 bytes
# (-Wstringop-overread) once that file shares a unity batch: a false positive of the same GCC
# family as the ones cmake/ImuwbCompilerOptions.cmake turns off.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(test_session PRIVATE -Wno-stringop-overread)
endif()
target_compile_definitions(test_session PRIVATE
  IMUWB_WRITER_HELPER="$<TARGET_FILE:session_writer_helper>")
imuwb_add_test(NAME test_session_writer_threads SOURCES test_writer_threads.cpp
               test_csv_parts_threads.cpp LIBS imuwb_session
               LABEL threads)
set_source_files_properties(test_resume.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
