imuwb_add_test(NAME test_pipeline
  SOURCES test_analyze.cpp
  LIBS imuwb_pipeline
  LABEL pipeline)

# Real recordings by other people (../shared/data): every reported term physically possible.
imuwb_add_test(NAME test_pipeline_real_noise
  SOURCES test_real_noise.cpp
  LIBS imuwb_pipeline imuwb_io
  LABEL pipeline
  TIMEOUT 300)
