// Welch PSD and the spectral check of a sinusoid (spectrum.hpp).
#include "imuwb/analysis/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>

#include <unsupported/Eigen/FFT>

#include "imuwb/analysis/uncertainty.hpp"

namespace imuwb::analysis {

namespace {

std::size_t floor_pow2(std::size_t n) {
    std::size_t p = 1;
    while (p * 2 <= n)
        p *= 2;
    return p;
}

// Power in the Hann main lobe: bins k-2 .. k+2 hold all but ~0.05 % of a sinusoid's power.
constexpr std::size_t kLobe = 2;

}  // namespace

Psd welch_psd(Samples x, double fs, std::size_t segment) {
    Psd p;
    if (x.size() < 16 || !(fs > 0)) return p;
    const std::size_t L = floor_pow2(std::clamp<std::size_t>(segment, 16, x.size()));
    const std::size_t hop = L / 2;
    std::vector<double> w(L), buf(L);
    double w2 = 0.0;
    for (std::size_t i = 0; i < L; ++i) {
        w[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                    static_cast<double>(L));
        w2 += w[i] * w[i];
    }
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> spec(L);
    p.fs = fs;
    p.segment = L;
    p.df = fs / static_cast<double>(L);
    p.density.assign(L / 2 + 1, 0.0);
    for (std::size_t start = 0; start + L <= x.size(); start += hop) {
        double mean = 0.0;
        for (std::size_t i = 0; i < L; ++i)
            mean += x[start + i];
        mean /= static_cast<double>(L);
        for (std::size_t i = 0; i < L; ++i)
            buf[i] = (x[start + i] - mean) * w[i];
        fft.fwd(spec.data(), buf.data(), static_cast<Eigen::Index>(L));
        for (std::size_t k = 0; k <= L / 2; ++k)
            p.density[k] += std::norm(spec[k]);
        ++p.segments;
    }
    // One-sided density: 2 |X|^2 / (fs sum w^2), bins 0 and L/2 once.
    const double scale = 1.0 / (fs * w2 * static_cast<double>(p.segments));
    for (std::size_t k = 0; k <= L / 2; ++k)
        p.density[k] *= (k == 0 || k == L / 2 ? 1.0 : 2.0) * scale;
    return p;
}

SpectralPeak check_sinusoid_in_spectrum(Samples x, double fs, double f) {
    SpectralPeak r;
    std::ostringstream note;
    if (!(f > 0) || !(fs > 0) || !(f < fs / 2)) {
        r.note = "no frequency to look for";
        return r;
    }
    // At least 8 bins below f, and two segments or more where the record is long enough.
    const double want = 8.0 * fs / f;
    const std::size_t n = x.size();
    const std::size_t L = floor_pow2(std::min<std::size_t>(
        n, static_cast<std::size_t>(std::max(16.0, std::pow(2.0, std::ceil(std::log2(want)))))));
    if (static_cast<double>(L) < 4.0 * fs / f || L < 64) {
        note << "the record (" << n << " samples) is too short to resolve " << f
             << " Hz in the spectrum";
        r.note = note.str();
        return r;
    }
    const Psd p = welch_psd(x, fs, L);
    const std::size_t k_lo =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(f / 2 / p.df)));
    const std::size_t k_hi =
        std::min(p.density.size() - 1, static_cast<std::size_t>(std::ceil(2 * f / p.df)));
    if (k_hi <= k_lo + 2 * kLobe + 2) {
        r.note = "too few spectral bins near the frequency";
        return r;
    }
    r.checked = true;
    std::size_t k = k_lo;
    for (std::size_t i = k_lo; i <= k_hi; ++i)
        if (p.density[i] > p.density[k]) k = i;
    const double fp = static_cast<double>(k) * p.df;
    // Background at the peak: the spectrum of a rate record is red (bias instability and
    // random walk rise to low frequencies), and a real disturbance is a hump, not one bin. So
    // the median density of a band on each side, clear of the hump ([fp/3, fp/1.5] and
    // [1.5 fp, 3 fp]), interpolated at fp on log axes (their geometric mean).
    auto band_median = [&](double f_from, double f_to) {
        std::vector<double> v;
        const auto i0 = static_cast<std::size_t>(std::max(1.0, std::ceil(f_from / p.df)));
        const auto i1 = static_cast<std::size_t>(
            std::min(static_cast<double>(p.density.size() - 1), std::floor(f_to / p.df)));
        for (std::size_t i = i0; i <= i1; ++i)
            if (i + kLobe + 1 < k || i > k + kLobe + 1) v.push_back(p.density[i]);
        if (v.empty()) return 0.0;
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    const double lo = band_median(fp / 3.0, fp / 1.5), hi = band_median(1.5 * fp, 3.0 * fp);
    // The median of chi-square(2K)/(2K) is a little under 1: its mean is what a bin averages to.
    const double dof = 2.0 * static_cast<double>(p.segments);
    const double med_to_mean = dof / chi2_quantile(0.5, dof);
    const double background =
        (lo > 0 && hi > 0 ? std::sqrt(lo * hi) : std::max(lo, hi)) * med_to_mean;
    r.ratio = background > 0 ? p.density[k] / background : 0.0;
    const double bins = static_cast<double>(k_hi - k_lo + 1);
    r.threshold = chi2_quantile(1.0 - 0.01 / bins, dof) / dof;
    r.found = r.ratio > r.threshold;
    r.frequency_hz = fp;
    r.bin_hz = p.df;
    // Its power: the density above the background over the hump (the Hann lobe at least, a
    // quarter of fp on each side at most), not clipped at zero so that noise does not add up.
    const auto half = std::max<std::size_t>(kLobe, static_cast<std::size_t>(0.25 * fp / p.df));
    double power = 0.0;  // unit^2
    for (std::size_t i = k > half ? k - half : 1; i <= std::min(k + half, p.density.size() - 1);
         ++i)
        power += (p.density[i] - background) * p.df;
    r.amplitude = std::sqrt(2.0 * std::max(0.0, power));
    note << "Welch PSD, " << p.segments << " Hann segments of " << p.segment << " samples (" << p.df
         << " Hz bins), searched " << k_lo * p.df << " - " << k_hi * p.df << " Hz";
    r.note = note.str();
    return r;
}

}  // namespace imuwb::analysis
