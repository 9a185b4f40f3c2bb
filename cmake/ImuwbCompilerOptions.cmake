# Warning and sanitizer flags shared by every target of the project.
add_library(imuwb_warnings INTERFACE)
target_compile_options(imuwb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                -Wnon-virtual-dtor -Wold-style-cast
                                                -Wcast-align -Wunused -Woverloaded-virtual
                                                -Wnull-dereference -Wimplicit-fallthrough)
if(IMUWB_WERROR)
  target_compile_options(imuwb_warnings INTERFACE -Werror)
endif()

if(IMUWB_SANITIZE AND IMUWB_TSAN)
  message(FATAL_ERROR "IMUWB_SANITIZE and IMUWB_TSAN cannot be combined")
endif()
if(IMUWB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(IMUWB_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(IMUWB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "IMUWB_FUZZ needs clang (configure with CMAKE_CXX_COMPILER=clang++-14)")
  endif()
  # ASan + UBSan everywhere; libFuzzer's coverage instrumentation (fuzzer-no-link) only in the
  # libraries the fuzz targets exercise (imuwb_core_library(... FUZZED)) and the targets
  # themselves: its comparison hooks made the numeric tests of the same tree (the asan preset)
  # up to 30 times slower than ASan alone, for coverage nobody reads. The fuzzer main is linked
  # only into fuzz targets.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# imuwb_fuzz_coverage(target): libFuzzer's coverage instrumentation, when IMUWB_FUZZ is on.
function(imuwb_fuzz_coverage target)
  if(IMUWB_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# Eigen produces -Wmaybe-uninitialized false positives on GCC 12 at -O2. GCC 12's inlined
# std::string copies give -Warray-bounds / -Wrestrict / -Wstringop-overflow false positives (GCC
# bugs 105329, 105651), seen here once libstdc++ comes from the precompiled header.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(imuwb_warnings INTERFACE -Wno-maybe-uninitialized)
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(imuwb_warnings INTERFACE -Wno-array-bounds -Wno-restrict
                                                    -Wno-stringop-overflow)
  endif()
endif()
