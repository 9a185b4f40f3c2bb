# The analysis pipeline (imuwb_pipeline), on synthetic and on real recordings.
imuwb_add_test(NAME test_pipeline
  SOURCES test_analyze.cpp test_real_noise.cpp test_spill_analyze.cpp
  LIBS imuwb_pipeline imuwb_io imuwb_sim
  LABEL pipeline
  TIMEOUT 300)
