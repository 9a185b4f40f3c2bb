// Rate or phase input -> the phase points the estimators difference (allan-variance.md s. 1),
// and the large buffers that hold them.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <span>
#include <vector>

#include "allan_kernels.hpp"
#include "imuwb/analysis/allan.hpp"

namespace imuwb::analysis {
namespace detail {

namespace {

template <class T>
long double accurate_sum_of(std::span<const T> v) {
    long double total = 0.0L;
    const std::size_t n = v.size();
    for (std::size_t b = 0; b < n; b += kBlock) {
        const std::size_t e = std::min(n, b + static_cast<std::size_t>(kBlock));
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        std::size_t i = b;
        for (; i + 4 <= e; i += 4) {
            s0 += static_cast<double>(v[i]);
            s1 += static_cast<double>(v[i + 1]);
            s2 += static_cast<double>(v[i + 2]);
            s3 += static_cast<double>(v[i + 3]);
        }
        for (; i < e; ++i)
            s0 += static_cast<double>(v[i]);
        total += static_cast<long double>((s0 + s1) + (s2 + s3));
    }
    return total;
}

// fill_phase on the storage's own type (float32 columns are read where they lie, in double).
template <class T>
void fill_phase_of(std::span<const T> data, InputKind input, double tau0, std::span<double> out) {
    const std::size_t n = data.size();
    if (input == InputKind::Rate) {
        // Leading zero, mean removed: x[k] = tau0 * sum_{i<k} (y[i] - mean). The running sum is
        // a long double `base` per block of 256 plus a small double `local` inside the block, so
        // that neither a large bias nor a long record loses digits (each x[k] carries one
        // rounding of its own, none accumulated), at the speed of a double loop.
        const double mean =
            n ? static_cast<double>(accurate_sum_of(data) / static_cast<long double>(n)) : 0.0;
        out[0] = 0.0;
        long double base = 0.0L;
        constexpr std::size_t kRun = 256;
        for (std::size_t b = 0; b < n; b += kRun) {
            const std::size_t e = std::min(n, b + kRun);
            const double bd = static_cast<double>(base);
            double local = 0.0;
            for (std::size_t i = b; i < e; ++i) {
                local += static_cast<double>(data[i]) - mean;
                out[i + 1] = tau0 * (bd + local);
            }
            base += local;
        }
        return;
    }
    // Phase: subtract the line through the end points (a constant phase and a constant
    // frequency offset), which every estimator here annihilates (second and third
    // differences; the TOTDEV reflection maps a line onto itself).
    if (n == 0) return;
    const long double first = data[0];
    const long double slope =
        n > 1 ? (static_cast<long double>(data[n - 1]) - first) / static_cast<long double>(n - 1)
              : 0.0L;
    for (std::size_t i = 0; i < n; ++i)
        out[i] = static_cast<double>(static_cast<long double>(data[i]) - first -
                                     slope * static_cast<long double>(i));
}

}  // namespace

long double accurate_sum(std::span<const double> v) {
    return accurate_sum_of(v);
}
long double accurate_sum(std::span<const float> v) {
    return accurate_sum_of(v);
}

void fill_phase(Samples data, InputKind input, double tau0, std::span<double> out) {
    data.visit([&](auto d) { fill_phase_of(d, input, tau0, out); });
}

}  // namespace detail

std::vector<double> to_phase(Samples data, InputKind input, double tau0) {
    std::vector<double> x(static_cast<std::size_t>(phase_count(input, data.size())));
    detail::fill_phase(data, input, tau0, x);
    return x;
}

}  // namespace imuwb::analysis
