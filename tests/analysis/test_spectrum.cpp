// The rate's spectrum (analysis/spectrum.hpp): Welch's density of white noise at its known
// level, a sinusoid of known frequency and amplitude found in it, and no peak where none is.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "imuwb/analysis/spectrum.hpp"

using namespace imuwb::analysis;

namespace {

// Tolerances, named: the mean of many averaged bins, and a sinusoid's amplitude and frequency.
constexpr double kDensityTol = 0.03;    // relative, mean over ~4000 bins of 30 segments
constexpr double kAmplitudeTol = 0.10;  // relative
constexpr double kFrequencyBins = 1.0;  // bins

std::vector<double> gaussian_white(std::size_t n, double sigma, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, sigma);
    std::vector<double> x(n);
    for (auto& v : x)
        v = g(rng);
    return x;
}

}  // namespace

TEST(Spectrum, WhiteNoiseHasItsOneSidedDensity) {
    const double fs = 200.0, sigma = 0.01;
    const auto x = gaussian_white(1 << 17, sigma, 3);
    const Psd p = welch_psd(x, fs, 8192);
    ASSERT_EQ(p.segment, 8192u);
    EXPECT_EQ(p.segments, 31u);  // (131072 - 8192) / 4096 + 1
    EXPECT_DOUBLE_EQ(p.df, fs / 8192.0);
    double mean = 0.0;
    for (std::size_t k = 1; k + 1 < p.density.size(); ++k)
        mean += p.density[k];
    mean /= static_cast<double>(p.density.size() - 2);
    const double expected = 2.0 * sigma * sigma / fs;  // sigma^2 spread over 0 .. fs/2
    EXPECT_NEAR(mean / expected, 1.0, kDensityTol);
}

TEST(Spectrum, ASinusoidInWhiteNoiseIsFoundWithItsFrequencyAndAmplitude) {
    const double fs = 100.0, f = 0.0415, a = 5e-4;  // an HVAC-like cycle, 24 s period
    auto x = gaussian_white(100'000, 3e-3, 7);               // 1000 s
    for (std::size_t i = 0; i < x.size(); ++i)
        x[i] += a * std::sin(2.0 * std::numbers::pi * f * static_cast<double>(i) / fs + 0.3);
    const SpectralPeak s = check_sinusoid_in_spectrum(x, fs, 0.8 * f);  // Allan's guess is rough
    ASSERT_TRUE(s.checked) << s.note;
    EXPECT_TRUE(s.found) << s.note << " ratio " << s.ratio << " threshold " << s.threshold;
    const double df = fs / 32768.0;
    EXPECT_NEAR(s.frequency_hz, f, kFrequencyBins * df) << s.note;
    EXPECT_NEAR(s.amplitude / a, 1.0, kAmplitudeTol) << s.note;
}

TEST(Spectrum, WhiteNoiseShowsNoPeakAlmostAlways) {
    int false_alarms = 0;
    for (unsigned seed = 0; seed < 40; ++seed) {
        const auto x = gaussian_white(100'000, 3e-3, 100 + seed);
        const SpectralPeak s = check_sinusoid_in_spectrum(x, 100.0, 0.05);
        ASSERT_TRUE(s.checked) << s.note;
        false_alarms += s.found ? 1 : 0;
    }
    EXPECT_LE(false_alarms, 3) << "the threshold allows 1 % per record";
}

TEST(Spectrum, ARecordTooShortForTheFrequencySaysSo) {
    const auto x = gaussian_white(2000, 1.0, 1);
    const SpectralPeak s = check_sinusoid_in_spectrum(x, 100.0, 0.05);  // 20 s, a 20 s period
    EXPECT_FALSE(s.checked);
    EXPECT_NE(s.note.find("too short"), std::string::npos) << s.note;
    EXPECT_FALSE(check_sinusoid_in_spectrum(x, 100.0, 0.0).checked);
    EXPECT_TRUE(welch_psd(std::vector<double>(8, 1.0), 100.0, 8).density.empty());
}
