# The workstation's tests drive the real MainWindow offscreen (QT_QPA_PLATFORM=offscreen).
# The window's worker threads hand their results over through QtConcurrent / QFuture and queued
# signals, i.e. Qt's futex-based queues, which ThreadSanitizer cannot see in an uninstrumented Qt:
# under TSan every such hand-over is reported (seen here, in SessionDocument's load -> analyse
# chain). These tests therefore run in the release and ASan builds (label ui) and not under TSan;
# the threads they exercise (the link, the pipeline, the writer) have TSan-checked tests of their
# own.
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
imuwb_add_test(NAME test_ui_smoke QT
  SOURCES test_main_window.cpp
  LIBS imuwb_ui Qt6::Test
  LABEL ui)
target_include_directories(test_ui_smoke PRIVATE ${CMAKE_SOURCE_DIR}/ui/src)

imuwb_add_test(NAME test_ui_desktop QT
  SOURCES test_ui_desktop.cpp
  LIBS imuwb_ui Qt6::Test
  LABEL ui
  TIMEOUT 120)
target_include_directories(test_ui_desktop PRIVATE ${CMAKE_SOURCE_DIR}/ui/src)

imuwb_add_test(NAME test_ui_units QT
  SOURCES test_ui_units.cpp
  LIBS imuwb_ui Qt6::Test
  LABEL ui)
target_include_directories(test_ui_units PRIVATE ${CMAKE_SOURCE_DIR}/ui/src)

foreach(t sessions exports live screenshots input)
  imuwb_add_test(NAME test_ui_${t} QT
    SOURCES test_ui_${t}.cpp
    LIBS imuwb_ui imuwb_cli Qt6::Test
    LABEL ui
    TIMEOUT 180)
  target_include_directories(test_ui_${t} PRIVATE ${CMAKE_SOURCE_DIR}/ui/src
                                                  ${CMAKE_SOURCE_DIR}/tests/support)
endforeach()
