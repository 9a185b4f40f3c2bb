# One helper registers every test executable: GoogleTest discovery, labels and timeouts.
find_package(GTest REQUIRED)
include(GoogleTest)

set(IMUWB_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of third-party VN-100 recordings (tests skip when it is absent)")
get_filename_component(IMUWB_SHARED_DATA_DIR "${IMUWB_SHARED_DATA_DIR}" ABSOLUTE)

# Test code is compiled at -O1 in the optimised builds: the libraries under test keep the
# build's own flags (-O2 in release), while GoogleTest's macros and the test bodies, whose
# optimisation is most of a test batch's compile time, need none of it (CI's release stage).
set(IMUWB_TEST_OPT "")
if(CMAKE_BUILD_TYPE MATCHES "^(RelWithDebInfo|Release)$")
  set(IMUWB_TEST_OPT -O1)
endif()

# imuwb_add_test(NAME name SOURCES a.cpp ... LIBS lib ... LABEL area [TIMEOUT s] [QT])
# gtest_discover_tests flattens list-valued test properties, so each test gets one label and the
# paths it needs are compiled into imuwb_test_support (tests/CMakeLists.txt).
function(imuwb_add_test)
  cmake_parse_arguments(T "QT" "NAME;TIMEOUT;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_LABEL)
    message(FATAL_ERROR "imuwb_add_test(${T_NAME}): give a LABEL")
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} imuwb_test_support GTest::gtest
                                          GTest::gtest_main imuwb_warnings)
  if(T_QT)
    target_compile_definitions(${T_NAME} PRIVATE IMUWB_QT_TEST=1)
  endif()
  # -fPIC for every test: Qt demands it of those that link Qt, and one flag set for all lets them
  # share one precompiled header (cmake/ImuwbPch.cmake).
  target_compile_options(${T_NAME} PRIVATE -fPIC ${IMUWB_TEST_OPT})
  imuwb_use_pch(${T_NAME} test)
  if(T_LABEL STREQUAL "threads")  # the ThreadSanitizer run builds and runs exactly these
    set_property(GLOBAL APPEND PROPERTY IMUWB_THREADED_TESTS ${T_NAME})
  endif()
  gtest_discover_tests(${T_NAME}
    DISCOVERY_TIMEOUT 60
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
               ENVIRONMENT "IMUWB_DATA_DIR=${IMUWB_BUILD_DATA_DIR}")
endfunction()
