# The UI-free core. Each area is its own static library so that the dependency graph is explicit:
#   protocol  <- session <- bag1 (ROS 1), bag2 (ROS 2 sqlite + MCAP), matlab  <- io (open any file)
#   analysis  <- noise
#   session + analysis + noise <- pipeline (analyse a whole session)
# None of them links Qt. The serial link (QtCore + Qt SerialPort) will be its own target, imuwb_link.

function(imuwb_core_library name)
  cmake_parse_arguments(L "FUZZED" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  file(GLOB_RECURSE hdrs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/imuwb/${name}/*.hpp)
  if(NOT srcs)  # an area with headers only (so far)
    add_library(imuwb_${name} INTERFACE)
    target_link_libraries(imuwb_${name} INTERFACE imuwb_common ${L_DEPS})
    return()
  endif()
  add_library(imuwb_${name} STATIC ${srcs} ${hdrs})
  target_include_directories(imuwb_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(imuwb_${name} PUBLIC imuwb_common ${L_DEPS} PRIVATE imuwb_warnings)
  set_target_properties(imuwb_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(L_FUZZED AND IMUWB_FUZZ)  # a tests/fuzz target feeds it: coverage-instrumented
    imuwb_fuzz_coverage(imuwb_${name})
    imuwb_use_pch(imuwb_${name} core_fuzz)  # clang refuses a header made without the coverage flag
  else()
    imuwb_use_pch(imuwb_${name} core)
  endif()
endfunction()

add_library(imuwb_common INTERFACE)
target_include_directories(imuwb_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(imuwb_common INTERFACE IMUWB_VERSION="${PROJECT_VERSION}")
target_link_libraries(imuwb_common INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json)
if(IMUWB_PCH)
  imuwb_pch_owner(imuwb_pch_core PIC HEADERS ${IMUWB_PCH_CORE} LIBS imuwb_common)
  if(IMUWB_FUZZ)
    imuwb_pch_owner(imuwb_pch_core_fuzz PIC HEADERS ${IMUWB_PCH_CORE} LIBS imuwb_common
                    OPTIONS -fsanitize=fuzzer-no-link)
  endif()
endif()

imuwb_core_library(protocol FUZZED)
imuwb_core_library(analysis DEPS Threads::Threads)
imuwb_core_library(noise DEPS imuwb_analysis)
imuwb_core_library(session DEPS imuwb_protocol FUZZED)

# Third-party file formats, each behind its own target.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)  # the MAT-file header scan inflates v5 compressed variables

# Debian's ROS 1 bag library: its headers include ROS 2 pluginlib, whose pkg-config file is
# missing, so the include paths and libraries are spelled out (debian-build-notes.md).
add_library(imuwb_rosbag_storage INTERFACE)
target_include_directories(imuwb_rosbag_storage SYSTEM INTERFACE
  /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils /usr/include/rcutils
  /usr/include/ament_index_cpp)
target_link_libraries(imuwb_rosbag_storage INTERFACE rosbag_storage roscpp_serialization rostime
  cpp_common console_bridge roslz4 boost_filesystem)

find_package(BZip2 REQUIRED)  # a cut bag's last bz2 chunk is decompressed as far as it goes
imuwb_core_library(bag1 DEPS imuwb_session imuwb_rosbag_storage BZip2::BZip2 PkgConfig::LZ4 FUZZED)
imuwb_core_library(bag2 DEPS imuwb_session SQLite::SQLite3 PkgConfig::ZSTD PkgConfig::LZ4 FUZZED)
# libhdf5 directly: MATLAB objects in v7.3 files (matio 1.5.23 skips them; matlab/mcos_v73.cpp)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
imuwb_core_library(matlab DEPS imuwb_session PkgConfig::MATIO PkgConfig::HDF5 ZLIB::ZLIB FUZZED)
imuwb_core_library(io DEPS imuwb_session imuwb_bag1 imuwb_bag2 imuwb_matlab)
# The column cache's key holds a hash of every loader's sources (cmake/DecodersHash.cmake): a
# cache written by a build that decodes differently is stale.
set(decoder_files "")
foreach(area protocol session bag1 bag2 matlab io)
  file(GLOB_RECURSE area_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/* ${CMAKE_CURRENT_SOURCE_DIR}/include/imuwb/${area}/*)
  list(APPEND decoder_files ${area_files})
endforeach()
list(REMOVE_ITEM decoder_files src/io/cached_open.cpp)  # the hash's user, not a loader
list(SORT decoder_files)
string(REPLACE ";" "\n" decoder_lines "${decoder_files}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/decoders.txt CONTENT "${decoder_lines}\n")
list(TRANSFORM decoder_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE decoder_paths)
set(decoders_hash_hpp ${CMAKE_CURRENT_BINARY_DIR}/generated/imuwb_decoders_hash.hpp)
add_custom_command(OUTPUT ${decoders_hash_hpp}
  COMMAND ${CMAKE_COMMAND} -DLIST=${CMAKE_CURRENT_BINARY_DIR}/decoders.txt
          -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${decoders_hash_hpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/DecodersHash.cmake
  DEPENDS ${decoder_paths} ${CMAKE_CURRENT_BINARY_DIR}/decoders.txt
          ${PROJECT_SOURCE_DIR}/cmake/DecodersHash.cmake
  COMMENT "Hashing the loaders' sources for the column cache's key" VERBATIM)
target_sources(imuwb_io PRIVATE ${decoders_hash_hpp})
target_include_directories(imuwb_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Statistics + Allan + noise parameters + datasheet comparison of a whole session (CLI, GUI, report).
imuwb_core_library(pipeline DEPS imuwb_session imuwb_analysis imuwb_noise Threads::Threads)

# The virtual VN-100 (device model, noise model, pseudo-terminal runner). Plain C++ + POSIX.
imuwb_core_library(sim DEPS imuwb_protocol imuwb_session imuwb_noise Threads::Threads util FUZZED)
# Calibration outputs (Kalibr imu.yaml, OpenVINS/VINS-Fusion YAML, plain JSON) from an analysis.
imuwb_core_library(calib DEPS imuwb_pipeline imuwb_noise)

# The serial link: QtCore + Qt SerialPort only (no QtGui), its own target so that the rest of core
# stays Qt-free. Worker object on its own QThread; see include/imuwb/link/.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core SerialPort)
file(GLOB_RECURSE link_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/link/*.cpp)
file(GLOB_RECURSE link_hdrs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/imuwb/link/*.hpp
                                               ${CMAKE_CURRENT_SOURCE_DIR}/src/link/*.hpp)
if(link_srcs)
  add_library(imuwb_link STATIC ${link_srcs} ${link_hdrs})
  set_target_properties(imuwb_link PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
  target_include_directories(imuwb_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(imuwb_link PUBLIC imuwb_common imuwb_protocol imuwb_session imuwb_sim
                                          Qt6::Core Qt6::SerialPort PRIVATE imuwb_warnings)
  imuwb_own_pch(imuwb_link ${IMUWB_PCH_QTCORE} <QSerialPort>)
else()
  add_library(imuwb_link INTERFACE)
  target_link_libraries(imuwb_link INTERFACE imuwb_common imuwb_protocol imuwb_session imuwb_sim
                                             Qt6::Core Qt6::SerialPort)
endif()

# Everything UI-free, for the CLI, the UI and the tests.
add_library(imuwb_core INTERFACE)
target_link_libraries(imuwb_core INTERFACE imuwb_protocol imuwb_analysis imuwb_noise imuwb_session
                                           imuwb_io imuwb_pipeline imuwb_sim imuwb_calib)

# pty_speed.cpp includes <asm/termbits.h> (termios2, for any baud), which cannot share a
# translation unit with <termios.h>: it is compiled on its own in a unity build.
set_source_files_properties(src/sim/pty_speed.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
