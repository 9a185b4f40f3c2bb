// Power-law noise identification by the lag-1 autocorrelation (Riley & Greenhall 2004;
// allan-variance.md section 4).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "imuwb/analysis/uncertainty.hpp"

namespace imuwb::analysis {
namespace {

constexpr std::size_t kMinPoints = kLag1MinPoints;

// Removes the least-squares polynomial of degree 1 or 2 in the sample index, using polynomials
// orthogonal on the centred index (exact least squares, no normal equations to go ill-conditioned).
void detrend(std::vector<double>& v, int degree) {
    const std::size_t n = v.size();
    const double centre = 0.5 * static_cast<double>(n - 1);
    double s0 = 0.0;  // sum of v
    double s1 = 0.0;  // sum of t v
    double tt = 0.0;  // sum of t^2
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) - centre;
        s0 += v[i];
        s1 += t * v[i];
        tt += t * t;
    }
    const double c0 = s0 / static_cast<double>(n);
    const double c1 = tt > 0.0 ? s1 / tt : 0.0;
    // p2(t) = t^2 - mean(t^2) is orthogonal to 1 and t on a symmetric grid.
    const double mean_t2 = tt / static_cast<double>(n);
    double c2 = 0.0;
    if (degree >= 2) {
        double s2 = 0.0;
        double pp = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double t = static_cast<double>(i) - centre;
            const double p2 = t * t - mean_t2;
            s2 += p2 * v[i];
            pp += p2 * p2;
        }
        c2 = pp > 0.0 ? s2 / pp : 0.0;
    }
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) - centre;
        v[i] -= c0 + c1 * t + c2 * (t * t - mean_t2);
    }
}

// Lag-1 autocorrelation r1 = sum (z_n - zbar)(z_{n+1} - zbar) / sum (z_n - zbar)^2 (Riley eq. 2).
// false when the series has no variance.
bool lag1(const std::vector<double>& z, double& r1) {
    double mean = 0.0;
    for (double v : z)
        mean += v;
    mean /= static_cast<double>(z.size());
    double num = 0.0;
    double den = 0.0;
    for (std::size_t i = 0; i < z.size(); ++i) {
        const double a = z[i] - mean;
        den += a * a;
        if (i + 1 < z.size()) num += a * (z[i + 1] - mean);
    }
    if (!(den > 0.0) || !std::isfinite(den) || !std::isfinite(num)) return false;
    r1 = num / den;
    return true;
}

}  // namespace

NoiseId identify_noise_lag1(Samples data, InputKind input, std::int64_t m, int dmax) {
    if (m < 1 || dmax < 1) return {};
    const auto um = static_cast<std::size_t>(m);
    std::vector<double> z;
    if (input == InputKind::Rate) {
        const std::size_t blocks = data.size() / um;
        if (blocks < kMinPoints) return {};
        z.reserve(blocks);
        for (std::size_t b = 0; b < blocks; ++b) {
            double s = 0.0;
            for (std::size_t i = 0; i < um; ++i)
                s += data[b * um + i];
            z.push_back(s / static_cast<double>(m));
        }
        // the linear trend (frequency drift) is removed below
    } else {
        if (data.empty() || (data.size() - 1) / um + 1 < kMinPoints) return {};
        z.reserve((data.size() - 1) / um + 1);
        for (std::size_t i = 0; i < data.size(); i += um)
            z.push_back(data[i]);
        // the quadratic trend (phase, frequency offset and drift) is removed below
    }
    // Non-finite input, or nothing left after the trend removal but rounding noise (a pure
    // polynomial): no noise to identify.
    double before = 0.0;
    for (double v : z) {
        if (!std::isfinite(v)) return {};
        before = std::max(before, std::fabs(v));
    }
    detrend(z, input == InputKind::Rate ? 1 : 2);
    double after = 0.0;
    for (double v : z)
        after = std::max(after, std::fabs(v));
    if (!(after > 1e-12 * before)) return {};

    int d = 0;
    double delta = 0.0;
    for (;;) {
        double r1 = 0.0;
        if (!lag1(z, r1)) return {};
        // r1 lies in [-1, 1]; keep 1 + r1 away from 0 (an alternating series) so delta is finite.
        delta = r1 / std::max(1.0 + r1, 1e-9);
        if (delta < 0.25 || d >= dmax) break;
        for (std::size_t i = 0; i + 1 < z.size(); ++i)
            z[i] = z[i + 1] - z[i];
        z.pop_back();
        ++d;
        if (z.size() < 2) return {};
    }
    const double two_delta = std::clamp(2.0 * delta, -4.0, 4.0);
    int alpha = -static_cast<int>(std::lround(two_delta)) - 2 * d;
    if (input == InputKind::Phase) alpha += 2;
    alpha = std::clamp(alpha, 2 - 2 * dmax, 2);
    return {alpha, true};
}

double b1_theory(std::int64_t M, int mu) {
    const double n = static_cast<double>(M);
    if (M < 2) return NAN;
    switch (mu) {
        case 2:
            return n * (n + 1.0) / 6.0;
        case 1:
            return n / 2.0;
        case 0:
            return n * std::log(n) / (2.0 * (n - 1.0) * std::log(2.0));
        case -1:
            return 1.0;
        case -2:
            return (n * n - 1.0) / (1.5 * n * (n - 1.0));
        default:
            return n * (1.0 - std::pow(n, mu)) / (2.0 * (n - 1.0) * (1.0 - std::pow(2.0, mu)));
    }
}

namespace {

bool b1_valid(double b1, std::int64_t M, std::int64_t m, int dmax) {
    return M >= 2 && m >= 1 && dmax >= 1 && std::isfinite(b1) && b1 > 0;
}

// The mu B1 calls, from the steepest (mu = 2) down: above the geometric mean of two neighbours'
// theory, the upper one; none below white FM's (phase noise).
std::optional<int> b1_mu(double b1, std::int64_t M) {
    for (int mu = 2; mu >= -1; --mu) {
        const double boundary = std::sqrt(b1_theory(M, mu) * b1_theory(M, mu - 1));
        if (b1 > boundary) return mu;
    }
    return std::nullopt;
}

}  // namespace

bool b1_needs_rn(double b1, std::int64_t M, std::int64_t m, int dmax) {
    return b1_valid(b1, M, m, dmax) && !b1_mu(b1, M);
}

NoiseId identify_noise_b1(double b1, std::int64_t M, double rn, std::int64_t m, int dmax) {
    if (!b1_valid(b1, M, m, dmax)) return {};
    if (const std::optional<int> mu = b1_mu(b1, M)) {
        const int alpha = -*mu - 1;
        return {std::clamp(alpha, 2 - 2 * dmax, 2), true};
    }
    // Phase noise by B1 (mu = -2 covers white and flicker PM): R(n) = MVAR / AVAR tells them
    // apart, and from white FM (R = 1/2), which B1 of a few averages can put here.
    if (!std::isfinite(rn)) return {2, false};
    const double pi2 = std::numbers::pi * std::numbers::pi;
    const double r_wpm = 1.0 / static_cast<double>(m);
    const double r_fpm =
        (3.0 * std::log(256.0 / 27.0) / (8.0 * pi2)) /
        ((1.038 + 3.0 * std::log(std::numbers::pi * static_cast<double>(m))) / (4.0 * pi2));
    const double r_wfm = 0.5;
    if (rn < std::sqrt(r_wpm * r_fpm)) return {2, true};
    if (rn < std::sqrt(r_fpm * r_wfm)) return {1, true};
    return {0, true};
}

int noise_id_dmax(Estimator e) noexcept {
    return (e == Estimator::HDEV || e == Estimator::OHDEV) ? 3 : 2;
}

}  // namespace imuwb::analysis
