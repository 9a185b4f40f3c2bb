# noise: units, noise parameters (slope method + NNLS fit), datasheets.
imuwb_add_test(NAME test_noise_units SOURCES test_units.cpp LIBS imuwb_noise LABEL noise)
imuwb_add_test(NAME test_noise_params SOURCES test_fit_exact.cpp test_synthetic.cpp
               LIBS imuwb_noise LABEL noise)
imuwb_add_test(NAME test_noise_datasheet SOURCES test_datasheet.cpp LIBS imuwb_noise LABEL noise)
# End to end through analysis::compute_allan (the "allan" engineer's implementation).
imuwb_add_test(NAME test_noise_allan_e2e SOURCES test_allan_e2e.cpp LIBS imuwb_noise LABEL noise)
# Known-truth records through the product's Allan path: exactly their own terms, all of them
# lower asymptotes of the curve.
imuwb_add_test(NAME test_noise_known_truth SOURCES test_known_truth.cpp LIBS imuwb_noise
               LABEL noise TIMEOUT 300)
