# The Qt Widgets workstation. Links the UI-free core; nothing in core links this.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts Concurrent Svg SerialPort)
set(CMAKE_AUTOMOC ON)

file(GLOB_RECURSE ui_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE ui_hdrs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp
                                             ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp)
add_library(imuwb_ui STATIC ${ui_srcs} ${ui_hdrs})
target_include_directories(imuwb_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(imuwb_ui PUBLIC imuwb_core imuwb_link imuwb_render Qt6::Widgets Qt6::Charts Qt6::Concurrent
                               Qt6::Svg PRIVATE imuwb_warnings)
imuwb_own_pch(imuwb_ui ${IMUWB_PCH_QTWIDGETS})
