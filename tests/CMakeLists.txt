# Every test is registered through imuwb_add_test (cmake/ImuwbTesting.cmake). Each area has its
# own folder and CMakeLists.txt.
add_library(imuwb_test_support STATIC support/test_data.cpp)
target_include_directories(imuwb_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(imuwb_test_support PUBLIC GTest::gtest PRIVATE imuwb_warnings)
# Compiled-in paths; environment variables of the same names (without _DEFAULT) override them.
target_compile_definitions(imuwb_test_support PUBLIC
  IMUWB_SHARED_DATA_DEFAULT="${IMUWB_SHARED_DATA_DIR}"
  IMUWB_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}"
  IMUWB_BINARY_DIR_DEFAULT="${CMAKE_BINARY_DIR}")

if(IMUWB_PCH)
  imuwb_pch_owner(imuwb_pch_test HEADERS ${IMUWB_PCH_CORE} <gtest/gtest.h> LIBS imuwb_common GTest::gtest
                  OPTIONS -fPIC ${IMUWB_TEST_OPT})
endif()

foreach(area protocol analysis noise session bag1 bag2 matlab io pipeline sim link calib render
             cli ui docs fuzz bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# `cmake --build --preset tsan --target imuwb_threaded_tests` builds what the tsan test preset
# runs (label "threads"), plus the executables those tests start.
get_property(imuwb_threaded GLOBAL PROPERTY IMUWB_THREADED_TESTS)
add_custom_target(imuwb_threaded_tests)
if(imuwb_threaded)
  add_dependencies(imuwb_threaded_tests ${imuwb_threaded} imuwb)
endif()
