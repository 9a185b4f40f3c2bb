# Fuzz targets: every tests/fuzz/fuzz_<area>_<what>.cpp defines LLVMFuzzerTestOneInput and links
# imuwb_<area>. Each is built two ways:
#   - always: a replay executable (replay_main.cpp) that feeds every file of its seed corpus
#     (tests/fuzz/corpus/<area>_<what>/ and the shared recordings) to the target; it runs in CTest;
#   - with IMUWB_FUZZ=ON (clang): a libFuzzer executable, run by tests/fuzz/run-fuzzers.sh.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(stem ${src} NAME_WE)           # fuzz_protocol_framer
  string(REGEX REPLACE "^fuzz_" "" target_name ${stem})  # protocol_framer
  string(REGEX MATCH "^[a-z]+[0-9]*" area ${target_name})      # protocol
  if(IMUWB_FUZZ)
    add_executable(${stem} ${src})
    target_link_libraries(${stem} PRIVATE imuwb_${area} imuwb_warnings)
    target_link_options(${stem} PRIVATE -fsanitize=fuzzer)
    imuwb_fuzz_coverage(${stem})
    target_compile_definitions(${stem} PRIVATE IMUWB_LIBFUZZER=1)
  endif()
  add_executable(${stem}_replay ${src} replay_main.cpp)
  target_link_libraries(${stem}_replay PRIVATE imuwb_${area} imuwb_warnings)
  add_test(NAME fuzz_replay.${target_name}
           COMMAND ${stem}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target_name}
                   ${IMUWB_SHARED_DATA_DIR})
  # The fuzzers' allocation rules (run-fuzzers.sh): under ASan a C allocation above 256 MiB fails
  # as it would on a machine without the memory, so that the committed crash seeds replay the
  # conditions they were found in. Without ASan the variable is ignored.
  set_tests_properties(fuzz_replay.${target_name} PROPERTIES LABELS fuzz TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1:max_allocation_size_mb=256")
endforeach()
