cmake_minimum_required(VERSION 3.25)
project(imu-workbench VERSION 0.1.0 DESCRIPTION "IMU Workbench: characterise an inertial sensor"
        HOMEPAGE_URL "https://example.invalid/imu-workbench" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(IMUWB_WERROR "Treat compiler warnings as errors" OFF)
option(IMUWB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(IMUWB_TSAN "Build with ThreadSanitizer" OFF)
option(IMUWB_FUZZ "Build libFuzzer fuzz targets (needs clang)" OFF)
option(IMUWB_BUILD_GUI "Build the Qt Widgets workstation" ON)
option(IMUWB_BUILD_TESTS "Build the tests" ON)
option(IMUWB_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ImuwbCompilerOptions)
include(ImuwbPch)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

# Install directories (CMAKE_INSTALL_DATADIR, ...) for every folder's install rules.
include(GNUInstallDirs)

# The build tree lays out the program's data as the package installs it, beside app/:
# build/<preset>/share/imu-workbench/{datasheets,samples} (imuwb/common/data_dir.hpp), so that no
# build-machine path is compiled into a binary.
set(IMUWB_BUILD_DATA_DIR ${CMAKE_BINARY_DIR}/share/imu-workbench)
file(GLOB imuwb_datasheet_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/resources/datasheets/*.json)
foreach(f ${imuwb_datasheet_files})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${IMUWB_BUILD_DATA_DIR}/datasheets/${n} COPYONLY)
endforeach()
add_subdirectory(core)
add_subdirectory(ui/render)  # QtGui-only drawing (report, plot export); the CLI's report uses it
if(IMUWB_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(IMUWB_BUILD_TESTS)
  enable_testing()
  include(ImuwbTesting)
  add_subdirectory(tests)
endif()

# Datasheet profiles, found at run time in <prefix>/share/imu-workbench/datasheets.
install(DIRECTORY resources/datasheets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/imu-workbench/datasheets
        FILES_MATCHING PATTERN "*.json")

# Desktop integration, man pages and the Debian package (cpack -G DEB): packaging/README.md.
include(packaging/cpack.cmake)
