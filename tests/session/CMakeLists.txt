imuwb_add_test(NAME test_session_builder SOURCES test_builder.cpp test_rate.cpp LIBS imuwb_session LABEL session)
imuwb_add_test(NAME test_session_format SOURCES test_format.cpp test_resume.cpp LIBS imuwb_session LABEL session)
imuwb_add_test(NAME test_session_raw SOURCES test_raw.cpp LIBS imuwb_session LABEL session)
imuwb_add_test(NAME test_session_csv SOURCES test_csv.cpp test_csv_stream.cpp LIBS imuwb_session LABEL session)

# A writer process that records forever; test_session_kill SIGKILLs it mid-session.
add_executable(session_writer_helper writer_helper.cpp)
target_link_libraries(session_writer_helper PRIVATE imuwb_session imuwb_warnings)
imuwb_add_test(NAME test_session_kill SOURCES test_kill.cpp LIBS imuwb_session LABEL session)
add_dependencies(test_session_kill session_writer_helper)
target_compile_definitions(test_session_kill PRIVATE
  IMUWB_WRITER_HELPER="$<TARGET_FILE:session_writer_helper>")
imuwb_add_test(NAME test_session_writer_threads SOURCES test_writer_threads.cpp LIBS imuwb_session
               LABEL threads)

# These files keep helpers of the same names as their neighbours' in their anonymous namespaces:
# each is its own translation unit in a unity build (cmake/ImuwbPch.cmake).
set_source_files_properties(test_resume.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
