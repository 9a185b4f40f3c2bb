# Precompiled headers: the heavy system headers that nearly every translation unit includes
# (nlohmann_json and Eigen through the core's public headers, GoogleTest in every test, Qt in the
# workstation), parsed once per kind of target instead of once per file.
#
# GCC uses a precompiled header only when the compile flags match the ones it was made with
# (-fPIC, -O, -g, -m and some -f options). So one small owner target per flag set holds each
# header, and the targets reuse it (target_precompile_headers REUSE_FROM):
#   imuwb_pch_core     plain C++ static libraries (PIC)
#   imuwb_pch_test     test executables, all compiled with -fPIC (Qt requires it of the ones that
#                      link Qt, and one flag set lets every test share the header)
#   Qt libraries       a header of their own each (imuwb_own_pch), with their Qt modules' headers
# -Winvalid-pch turns a silently ignored header (a flag mismatch) into a build error with -Werror.
option(IMUWB_PCH "Use precompiled headers" ON)
set(IMUWB_PCH_CHECK "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(IMUWB_PCH_CHECK -Winvalid-pch)
endif()

set(IMUWB_PCH_STD <algorithm> <array> <atomic> <chrono> <cmath> <cstdint> <cstring> <filesystem>
    <fstream> <functional> <map> <memory> <mutex> <optional> <set> <span> <sstream> <string>
    <string_view> <thread> <unordered_map> <utility> <variant> <vector>)
set(IMUWB_PCH_CORE ${IMUWB_PCH_STD} <Eigen/Core> <nlohmann/json.hpp>)
# The Qt targets have a header of their own each (their Qt modules and flags differ, and a header
# must never bring QtGui into imuwb_link or QtWidgets into imuwb_render).
set(IMUWB_PCH_QTCORE ${IMUWB_PCH_CORE} <QByteArray> <QObject> <QString> <QStringList> <QTimer>)
set(IMUWB_PCH_QTGUI ${IMUWB_PCH_QTCORE} <QColor> <QFont> <QFontMetricsF> <QImage> <QPainter>
    <QPainterPath> <QPen>)
set(IMUWB_PCH_QTWIDGETS ${IMUWB_PCH_QTGUI} <QtWidgets/QWidget> <QtWidgets/QLabel>
    <QtWidgets/QComboBox> <QtWidgets/QVBoxLayout> <QtWidgets/QHBoxLayout> <QtWidgets/QPushButton>
    <QtCharts/QChart> <QtCharts/QLineSeries> <QtCharts/QValueAxis>)

function(imuwb_pch_owner name)
  cmake_parse_arguments(P "PIC" "" "HEADERS;LIBS;OPTIONS" ${ARGN})
  set(src ${CMAKE_BINARY_DIR}/pch/${name}.cpp)
  if(NOT EXISTS ${src})
    file(WRITE ${src} "// Owner of the ${name} precompiled header (cmake/ImuwbPch.cmake).\n")
  endif()
  add_library(${name} STATIC ${src})
  target_link_libraries(${name} PRIVATE ${P_LIBS} imuwb_warnings)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ${P_PIC} AUTOMOC OFF)
  target_precompile_headers(${name} PRIVATE ${P_HEADERS})
  target_compile_options(${name} PRIVATE ${IMUWB_PCH_CHECK} ${P_OPTIONS})
endfunction()

# imuwb_use_pch(target core|test|qt)
function(imuwb_use_pch target kind)
  if(NOT IMUWB_PCH)
    return()
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  if(NOT TARGET imuwb_pch_${kind})
    message(FATAL_ERROR "imuwb_use_pch(${target} ${kind}): no owner imuwb_pch_${kind}")
  endif()
  target_precompile_headers(${target} REUSE_FROM imuwb_pch_${kind})
  target_compile_options(${target} PRIVATE ${IMUWB_PCH_CHECK})
endfunction()

# imuwb_own_pch(target header...): a precompiled header of the target's own (Qt targets).
function(imuwb_own_pch target)
  if(NOT IMUWB_PCH)
    return()
  endif()
  target_precompile_headers(${target} PRIVATE ${ARGN})
  target_compile_options(${target} PRIVATE ${IMUWB_PCH_CHECK})
endfunction()

# Unity builds: the sources of a target compiled a few at a time as one translation unit, so that
# the inline code of the headers (nlohmann_json, Eigen, GoogleTest, Qt) is parsed, instantiated
# and optimised once per batch instead of once per file; at -O2 that code generation, not the
# parsing, is most of a file's compile time here. Names in a file's anonymous namespace must
# therefore be unique within its target.
option(IMUWB_UNITY "Compile each target in batches of sources (unity build)" ON)
set(IMUWB_UNITY_BATCH 6 CACHE STRING "Sources per unity batch")
if(IMUWB_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${IMUWB_UNITY_BATCH})
  # A batch #includes its .cpp files, so GCC takes a test fixture in a file's anonymous namespace
  # for a header's type with internal linkage (-Wsubobject-linkage): no hazard in a .cpp.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(imuwb_warnings INTERFACE -Wno-subobject-linkage)
  endif()
endif()
