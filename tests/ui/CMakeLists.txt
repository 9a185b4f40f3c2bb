# The workstation's tests drive the real MainWindow offscreen (QT_QPA_PLATFORM=offscreen).
# The window's worker threads hand their results over through QtConcurrent / QFuture and queued
# signals, i.e. Qt's futex-based queues, which ThreadSanitizer cannot see in an uninstrumented Qt:
# under TSan every such hand-over is reported (seen here, in SessionDocument's load -> analyse
# chain). These tests therefore run in the release and ASan builds (label ui) and not under TSan;
# the threads they exercise (the link, the pipeline, the writer) have TSan-checked tests of their
# own.
# One executable for the area (CTest still runs each test in its own process): its sources are
# compiled in unity batches, so Qt, GoogleTest and the UI headers are parsed once per batch.
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
imuwb_add_test(NAME test_ui QT
  SOURCES test_main_window.cpp test_ui_desktop.cpp test_ui_units.cpp test_ui_sessions.cpp
          test_ui_exports.cpp test_ui_live.cpp test_ui_screenshots.cpp test_ui_input.cpp test_ui_calibration.cpp
  LIBS imuwb_ui imuwb_cli Qt6::Test
  LABEL ui
  TIMEOUT 180)
target_include_directories(test_ui PRIVATE ${CMAKE_SOURCE_DIR}/ui/src ${CMAKE_SOURCE_DIR}/tests/support)
