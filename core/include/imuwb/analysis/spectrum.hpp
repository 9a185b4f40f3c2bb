#pragma once
// The power spectral density of a rate record (Welch: Hann-windowed segments, half overlapping,
// averaged), and the check of a sinusoidal disturbance the Allan fit found against it (issue 13,
// item 3: the spectrum must show the same peak). Plain C++20 + Eigen's FFT.
#include <cstddef>
#include <span>
#include <string>
#include <vector>
#include "imuwb/common/samples.hpp"

namespace imuwb::analysis {

struct Psd {
    double fs = 0.0;              // sample rate (Hz)
    double df = 0.0;              // bin width (Hz) = fs / segment
    std::size_t segment = 0;      // samples per segment (a power of two)
    std::size_t segments = 0;     // averaged
    std::vector<double> density;  // one-sided, unit^2 / Hz, bins 0 .. segment / 2 (bin k at k df)
};

// Welch's estimate with `segment` samples per segment (rounded down to a power of two, at most
// the record). The mean of each segment is removed. Empty when the record has fewer than 16
// samples or fs <= 0.
Psd welch_psd(Samples x, double fs, std::size_t segment);

struct SpectralPeak {
    bool checked = false;       // false: the record cannot resolve the frequency (see note)
    bool found = false;         // a peak stands out of the background where it was looked for
    double frequency_hz = 0.0;  // of the peak bin
    double bin_hz = 0.0;        // the spectrum's resolution: frequency_hz is good to this
    double amplitude = 0.0;     // of the sinusoid, from the power in the peak above the background
    double ratio = 0.0;         // peak bin over the background (median density around it)
    double threshold = 0.0;     // the ratio a peak needs: chi-square of the averaged bins, 1 %
                                // false alarms over the bins searched
    std::string note;           // what was done, or why nothing could be
};

// Looks for the peak of a sinusoid near `frequency_hz` (between half and twice it) in the
// spectrum of `x`: the segment is chosen so that the frequency lies at least 8 bins up, with
// at least 2 segments when the record allows.
SpectralPeak check_sinusoid_in_spectrum(Samples x, double fs, double frequency_hz);

}  // namespace imuwb::analysis
