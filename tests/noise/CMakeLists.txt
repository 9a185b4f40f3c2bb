# The noise terms (imuwb_noise): one executable, compiled in unity batches.
imuwb_add_test(NAME test_noise
  SOURCES test_units.cpp test_fit_exact.cpp test_synthetic.cpp test_datasheet.cpp
          test_allan_e2e.cpp test_known_truth.cpp
  LIBS imuwb_noise
  LABEL noise
  TIMEOUT 300)
