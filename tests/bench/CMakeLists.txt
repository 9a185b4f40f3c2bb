# Google Benchmark targets: every tests/bench/bench_<area>_<what>.cpp links imuwb_<area> (plus
# whatever it lists in a "// bench-libs: a b" first line). tests/bench/run.sh runs them all and
# prints the figures. Benchmarks are not tests: CTest only checks that each one starts
# (--benchmark_list_tests), so that they cannot silently rot.
if(NOT IMUWB_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^bench_" "" target_name ${stem})
  string(REGEX MATCH "^[a-z]+[0-9]*" area ${target_name})
  file(STRINGS ${src} first_line LIMIT_COUNT 1)
  set(extra "")
  if(first_line MATCHES "^// bench-libs:(.*)$")
    separate_arguments(extra UNIX_COMMAND "${CMAKE_MATCH_1}")
  endif()
  add_executable(${stem} ${src})
  target_link_libraries(${stem} PRIVATE imuwb_${area} ${extra} benchmark::benchmark
                                        benchmark::benchmark_main imuwb_warnings)
  # The core's precompiled header (standard library, Eigen, nlohmann_json) and its flag set.
  target_compile_options(${stem} PRIVATE -fPIC)
  imuwb_use_pch(${stem} core)
  add_test(NAME bench_lists.${target_name} COMMAND ${stem} --benchmark_list_tests)
  set_tests_properties(bench_lists.${target_name} PROPERTIES LABELS bench TIMEOUT 60)
endforeach()

# tests/bench/day.sh on a short record: the script and the workstation's --timings keep working
# (the day-long figures themselves are run by hand: docs/benchmarks.md).
add_test(NAME bench_day_script
         COMMAND ${CMAKE_SOURCE_DIR}/tests/bench/day.sh ${CMAKE_BINARY_DIR} --seconds 20 --gui
                 --dir ${CMAKE_BINARY_DIR}/test-scratch/bench_day)
# Its 20 s file counts as large (IMUWB_COLUMN_CACHE_MIN_MB=0): the second runs read the cache.
set_tests_properties(bench_day_script PROPERTIES LABELS bench TIMEOUT 120
  ENVIRONMENT "IMUWB_COLUMN_CACHE_MIN_MB=0"
  PASS_REGULAR_EXPRESSION "imu-workbench \\(from the cache\\): analysed after"
  FAIL_REGULAR_EXPRESSION "the cache was not read")
