# The render library (plots, documents, the lab report) and `imuwb report`: Qt Gui on the
# offscreen platform; one executable (the concurrent batch is labelled threads: its own).
imuwb_add_test(NAME test_render
  SOURCES test_render_plot.cpp test_render_report.cpp test_render_cli.cpp
  LIBS imuwb_cli imuwb_render
  LABEL render
  TIMEOUT 300
  QT)
imuwb_add_test(NAME test_render_batch
  SOURCES test_render_batch.cpp
  LIBS imuwb_cli
  LABEL threads
  TIMEOUT 600
  QT)
imuwb_add_test(NAME test_packaging_files
  SOURCES test_packaging_files.cpp
  LIBS imuwb_session
  LABEL packaging)
