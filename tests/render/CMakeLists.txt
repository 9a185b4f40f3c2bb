# The render library (plots, documents, the lab report): Qt Gui on the offscreen platform.
imuwb_add_test(NAME test_render_plot
  SOURCES test_render_plot.cpp
  LIBS imuwb_render
  LABEL render
  QT)
imuwb_add_test(NAME test_render_report
  SOURCES test_render_report.cpp
  LIBS imuwb_render
  LABEL render
  TIMEOUT 300
  QT)
# `imuwb report` in-process, compared with `imuwb analyze --json`.
imuwb_add_test(NAME test_render_cli
  SOURCES test_render_cli.cpp
  LIBS imuwb_cli
  LABEL render
  TIMEOUT 300
  QT)
# Batch reports: sessions analysed on two worker threads.
# Under ThreadSanitizer the concurrent batch takes about 160 s on 2 cores (fresh root, session 5).
imuwb_add_test(NAME test_render_batch
  SOURCES test_render_batch.cpp
  LIBS imuwb_cli
  LABEL threads
  TIMEOUT 600
  QT)
# The package's desktop file, metainfo, MIME type and icons (source tree).
imuwb_add_test(NAME test_packaging_files
  SOURCES test_packaging_files.cpp
  LIBS imuwb_session
  LABEL packaging)
