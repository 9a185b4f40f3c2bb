# imuwb_render: plots, tables and documents drawn with QPainter (QtGui + QtSvg, no QtWidgets), so
# that headless `imuwb report` renders vector PDF/SVG and PNG through the offscreen platform, and the
# workstation reuses the same drawing for its report. Nothing in core links this.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Svg)
file(GLOB_RECURSE render_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE render_hdrs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp)
if(render_srcs)
  add_library(imuwb_render STATIC ${render_srcs} ${render_hdrs})
  set_target_properties(imuwb_render PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
  target_include_directories(imuwb_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(imuwb_render PUBLIC imuwb_core Qt6::Gui Qt6::Svg PRIVATE imuwb_warnings)
  imuwb_own_pch(imuwb_render ${IMUWB_PCH_QTGUI})
else()
  add_library(imuwb_render INTERFACE)
  target_link_libraries(imuwb_render INTERFACE imuwb_core Qt6::Gui Qt6::Svg)
endif()
