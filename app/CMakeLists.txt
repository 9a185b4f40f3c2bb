# The subcommands of imuwb, as a library so that tests can run them in-process.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_library(imuwb_cli STATIC ${cli_srcs})
target_include_directories(imuwb_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(imuwb_cli PUBLIC imuwb_core imuwb_link imuwb_render PRIVATE imuwb_warnings)
set_target_properties(imuwb_cli PROPERTIES AUTOMOC ON)
imuwb_own_pch(imuwb_cli ${IMUWB_PCH_QTGUI})

add_executable(imuwb main_cli.cpp)
target_link_libraries(imuwb PRIVATE imuwb_cli imuwb_warnings)
install(TARGETS imuwb RUNTIME DESTINATION bin)

# The bundled sample session: a deterministic one-hour stationary VN-100 session at 40 Hz, made
# by the simulator at build time, installed with the app and offered at first launch.
set(IMUWB_SAMPLE_SESSION ${IMUWB_BUILD_DATA_DIR}/samples/vn100-stationary-1h-40hz.imuwb)
add_custom_command(OUTPUT ${IMUWB_SAMPLE_SESSION}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${IMUWB_BUILD_DATA_DIR}/samples
  COMMAND $<TARGET_FILE:imuwb> simulate --duration 3600 --rate 40 --seed 1
          --out ${IMUWB_SAMPLE_SESSION}
  DEPENDS imuwb
  COMMENT "Simulating the sample session (1 h of a stationary VN-100 at 40 Hz)"
  VERBATIM)
add_custom_target(imuwb_sample_session ALL DEPENDS ${IMUWB_SAMPLE_SESSION})
install(FILES ${IMUWB_SAMPLE_SESSION} DESTINATION ${CMAKE_INSTALL_DATADIR}/imu-workbench/samples)

if(IMUWB_BUILD_GUI)
  add_executable(imu-workbench main_gui.cpp)
  target_link_libraries(imu-workbench PRIVATE imuwb_ui imuwb_warnings)
  install(TARGETS imu-workbench RUNTIME DESTINATION bin)
endif()
