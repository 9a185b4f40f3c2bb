// Sorting and the Anderson-Darling normality test (statistics.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "imuwb/analysis/special_functions.hpp"
#include "imuwb/analysis/statistics.hpp"
#include "imuwb/common/huge_pages.hpp"

namespace imuwb::analysis {
namespace {

// log Phi(z), accurate far into the lower tail (where Phi underflows).
double log_normal_cdf(double z) {
    if (z > -30.0) return std::log(normal_cdf(z));
    // Asymptotic Mills ratio: Phi(z) ~ phi(z) / |z| (1 - 1/z^2 + 3/z^4).
    const double z2 = z * z;
    return -0.5 * z2 - std::log(-z) - 0.5 * std::log(2.0 * std::numbers::pi) +
           std::log1p(-1.0 / z2 + 3.0 / (z2 * z2));
}

}  // namespace

namespace {

// Order-preserving map of a double's bits to an unsigned key (negative: all bits flipped;
// positive: sign bit set), so that unsigned order is numeric order (-0 sorts before +0; they
// compare equal as doubles, which is all that quantiles and the tests care about).
std::uint64_t key_of(double x) noexcept {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return (u >> 63) ? ~u : (u | (std::uint64_t{1} << 63));
}

double value_of(std::uint64_t k) noexcept {
    const std::uint64_t u = (k >> 63) ? (k & ~(std::uint64_t{1} << 63)) : ~k;
    double x;
    std::memcpy(&x, &u, sizeof x);
    return x;
}

std::uint32_t key_of(float x) noexcept {
    std::uint32_t u;
    std::memcpy(&u, &x, sizeof u);
    return (u >> 31) ? ~u : (u | (std::uint32_t{1} << 31));
}

float value_of(std::uint32_t k) noexcept {
    const std::uint32_t u = (k >> 31) ? (k & ~(std::uint32_t{1} << 31)) : ~k;
    float x;
    std::memcpy(&x, &u, sizeof x);
    return x;
}

// LSD radix sort, one pass of 8 bits per byte of the key; a pass whose digit is the same for
// every key is skipped. Returns where the sorted keys are (`keys` or `tmp`, by the number of
// passes that ran).
template <class Key>
const Key* radix_sort(Key* keys, Key* tmp, std::size_t n) {
    constexpr std::size_t kDigits = sizeof(Key);
    if (n < 2) return keys;
    std::array<std::array<std::size_t, 256>, kDigits> hist{};
    for (std::size_t i = 0; i < n; ++i) {
        const Key k = keys[i];
        for (std::size_t d = 0; d < kDigits; ++d)
            ++hist[d][(k >> (8 * d)) & 0xFF];
    }
    for (std::size_t d = 0; d < kDigits; ++d) {
        auto& h = hist[d];
        if (h[(keys[0] >> (8 * d)) & 0xFF] == n) continue;  // every key has this digit
        std::size_t pos = 0;
        for (auto& c : h) {
            const std::size_t cnt = c;
            c = pos;
            pos += cnt;
        }
        for (std::size_t i = 0; i < n; ++i) {
            const Key k = keys[i];
            tmp[h[(k >> (8 * d)) & 0xFF]++] = k;
        }
        std::swap(keys, tmp);
    }
    return keys;
}

// The finite values of `data`, sorted, as Value (the keys' own width).
template <class Value, class Key, class In>
std::vector<Value> sorted_finite_of(const In& data) {
    std::vector<Value> v;
    if (data.size() < 4096) {
        v.reserve(data.size());
        for (std::size_t i = 0; i < data.size(); ++i)
            if (std::isfinite(data[i])) v.push_back(static_cast<Value>(data[i]));
        std::sort(v.begin(), v.end());
        return v;
    }
    HugeArray<Key> a(data.size()), b(data.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < data.size(); ++i)
        if (std::isfinite(data[i])) a[n++] = key_of(static_cast<Value>(data[i]));
    const Key* sorted = radix_sort(a.data(), b.data(), n);
    // The scratch that does not hold the result goes before the result is made: at most two
    // arrays of the data's size live at once, not three (a day at 200 Hz: 277 MB less a channel).
    if (sorted == a.data())
        b = HugeArray<Key>();
    else
        a = HugeArray<Key>();
    v.reserve(n);
    advise_huge_pages(v.data(), v.capacity() * sizeof(Value));
    for (std::size_t i = 0; i < n; ++i)
        v.push_back(value_of(sorted[i]));
    return v;
}

}  // namespace

// Measured here on 9 x 720k noisy doubles (CPU time, busy machine): std::sort on a plain vector
// 620-760 ms; this radix sort on huge-page scratch 110-160 ms. On 4 KiB pages the radix sort
// lost: its scratch arrays' page faults cost more than the sort (see common/huge_pages.hpp).
std::vector<double> sorted_finite(Samples data) {
    return sorted_finite_of<double, std::uint64_t>(data);
}

std::vector<float> sorted_finite_f32(std::span<const float> data) {
    return sorted_finite_of<float, std::uint32_t>(data);
}

AndersonDarling anderson_darling_normal(Samples sorted, double mean, double stddev) {
    const std::size_t n = sorted.size();
    if (n < 8 || !(stddev > 0.0) || !std::isfinite(stddev)) return {0.0, 1.0};
    // A^2 = -n - (1/n) sum_{i=1}^{n} (2i - 1) [ln F(x_i) + ln(1 - F(x_{n+1-i}))]
    // Each x_i enters twice: (2i+1) ln F(x_i) and (2(n-1-i)+1) ln(1 - F(x_i)). Both logs come
    // from one tail probability t = Phi(-|z|): the tail side is ln t, the bulk side log1p(-t).
    // A sensor's values are quantised (VectorNav ASCII: a few thousand distinct values in a
    // day's 17 M samples), so the sorted data come in runs of equal values: the logs of a run
    // are computed once (the same function of the same value: the same result, faster).
    double acc = 0.0;
    double last = std::numeric_limits<double>::quiet_NaN(), log_f = 0.0, log_sf = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        if (const double v = sorted[i]; !(v == last)) {
            last = v;
            const double z = (v - mean) / stddev;
            const double az = std::fabs(z);
            const double t = 0.5 * std::erfc(az / std::numbers::sqrt2);
            const double log_tail = az < 30.0 ? std::log(t) : log_normal_cdf(-az);
            const double log_bulk = std::log1p(-t);
            log_f = z < 0.0 ? log_tail : log_bulk;   // ln F(z)
            log_sf = z < 0.0 ? log_bulk : log_tail;  // ln(1 - F(z))
        }
        acc += static_cast<double>(2 * i + 1) * log_f +
               static_cast<double>(2 * (n - 1 - i) + 1) * log_sf;
    }
    const auto dn = static_cast<double>(n);
    const double a2 = -dn - acc / dn;
    const double a = a2 * (1.0 + 0.75 / dn + 2.25 / (dn * dn));
    // D'Agostino & Stephens (1986), Goodness-of-Fit Techniques, Table 4.9 (case 3).
    double p;
    if (a >= 0.6) {
        // The fit's quadratic turns upward past a = 153 (p ~ 1e-190 there): hold it at its minimum.
        const double ac = std::min(a, 153.0);
        p = std::exp(1.2937 - 5.709 * ac + 0.0186 * ac * ac);
    } else if (a >= 0.34) {
        p = std::exp(0.9177 - 4.279 * a - 1.38 * a * a);
    } else if (a >= 0.2) {
        p = 1.0 - std::exp(-8.318 + 42.796 * a - 59.938 * a * a);
    } else {
        p = 1.0 - std::exp(-13.436 + 101.14 * a - 223.73 * a * a);
    }
    if (!std::isfinite(p)) p = 0.0;
    return {a, std::clamp(p, 0.0, 1.0)};
}

}  // namespace imuwb::analysis
