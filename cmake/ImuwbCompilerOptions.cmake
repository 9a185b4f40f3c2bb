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
  # Instrument everything for coverage; the fuzzer main is linked only into fuzz targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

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
