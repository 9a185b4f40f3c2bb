// Incomplete gamma function, its inverse and the normal distribution (special_functions.hpp).
//
// P(a, x) = x^a e^-x / Gamma(a+1) * sum_n x^n / ((a+1)...(a+n))      (series, x < a + 1)
// Q(a, x) = x^a e^-x / Gamma(a) * 1 / (x + 1 - a - 1 (1 - a) / (x + 3 - a - ...))  (x >= a + 1)
// The common factor x^a e^-x / Gamma(a+1) is computed as
//   exp(a (log1p(t) - t)) / sqrt(2 pi a) / exp(stirling_error(a)),  t = (x - a) / a,
// which keeps its relative accuracy for a in the millions (the naive a log x - x - lgamma(a+1)
// cancels about 7 digits there).
#include "imuwb/analysis/special_functions.hpp"

#include <math.h>  // lgamma_r

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace imuwb::analysis {

namespace {
// std::lgamma writes the global `signgam`: a data race when two analyses run at once (found by
// ThreadSanitizer in the batch report, two sessions analysed on two threads). lgamma_r does not.
double log_gamma(double x) noexcept {
    int sign = 0;
    return ::lgamma_r(x, &sign);
}
}  // namespace
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// log(x / a) - (x - a) / a = log(1 + t) - t with t = (x - a) / a, without cancellation: by a
// series in t for small t, and from log x - log a (not log1p(t): 1 + t would lose the low digits
// of a tiny x) otherwise.
double log1pmx(double x, double a) {
    const double t = (x - a) / a;
    if (std::fabs(t) > 0.5) return (std::log(x) - std::log(a)) - t;
    // u = t / (2 + t): log1p(t) = 2 (u + u^3/3 + u^5/5 + ...) and t - 2u = t u.
    const double u = t / (2.0 + t);
    const double u2 = u * u;
    double term = u * u2;  // u^3
    double sum = 0.0;
    for (int k = 3; k < 200; k += 2) {
        const double add = term / k;
        sum += add;
        if (std::fabs(add) <= kEps * std::fabs(sum)) break;
        term *= u2;
    }
    return 2.0 * sum - t * u;
}

// x^a e^-x / Gamma(a + 1), for a > 0 and x > 0.
double power_factor(double a, double x) {
    const double log_f =
        a * log1pmx(x, a) - 0.5 * std::log(2.0 * std::numbers::pi * a) - stirling_error(a);
    return std::exp(log_f);
}

// Series sum_n x^n / ((a+1)...(a+n)); converges for all x, fast for x < a + 1.
double p_series(double a, double x) {
    double term = 1.0;
    double sum = 1.0;
    const int max_iter = 1000 + static_cast<int>(30.0 * std::sqrt(a + x));
    for (int n = 1; n < max_iter; ++n) {
        term *= x / (a + n);
        sum += term;
        if (term <= kEps * sum) break;
    }
    return sum;
}

// Continued fraction for Q(a, x) / (x^a e^-x / Gamma(a)), modified Lentz; for x >= a + 1.
double q_fraction(double a, double x) {
    constexpr double tiny = 1e-300;
    double b = x + 1.0 - a;
    double c = 1.0 / tiny;
    double d = 1.0 / b;
    double h = d;
    const int max_iter = 1000 + static_cast<int>(30.0 * std::sqrt(a + x));
    for (int i = 1; i < max_iter; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::fabs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::fabs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::fabs(delta - 1.0) <= kEps) break;
    }
    return h;
}

bool bad_args(double a, double x) {
    return !(a > 0.0) || !(x >= 0.0) || std::isinf(a);
}

// Solves G(x) = target where G is P (lower = true) or Q, with target <= 0.5 (the smaller tail).
double gamma_inv_tail(double a, double target, bool lower) {
    // Start: Wilson-Hilferty for chi-square with 2a degrees of freedom, in x = chi2 / 2.
    const double nu = 2.0 * a;
    const double z = lower ? normal_quantile(target) : -normal_quantile(target);
    const double s = 2.0 / (9.0 * nu);
    const double wh = 1.0 - s + z * std::sqrt(s);
    double x = wh > 0.0 ? 0.5 * nu * wh * wh * wh : 0.0;
    if (lower) {
        // Small-x start from P(a, x) ~ x^a / Gamma(a + 1); better for small a (for large a it
        // is far off: a = 1924, p = 0.16 started at 709 instead of 1880, where the density
        // underflows and Newton jumped to 3e307, then to infinity: edf 3825-3870 had no upper
        // confidence bound).
        const double xs = std::exp((std::log(target) + log_gamma(a + 1.0)) / a);
        if (x <= 0.0 || (a < 10.0 && xs < 0.5 * a && xs < x)) x = xs;
    } else if (x <= 0.0) {
        x = a;
    }
    if (!(x > 0.0) || std::isinf(x)) x = std::max(a, 1e-300);

    double lo = 0.0;   // G is on the "too little probability on the lower side" at lo
    double hi = kInf;  // and on the other side at hi
    for (int iter = 0; iter < 200; ++iter) {
        const double g = lower ? gamma_p(a, x) : gamma_q(a, x);
        const double f = g - target;
        if (f == 0.0) return x;
        // P increasing, Q decreasing: a root lies above x when (P < p) or (Q > q).
        if ((lower && f < 0.0) || (!lower && f > 0.0)) {
            lo = x;
        } else {
            hi = x;
        }
        const double density = a * power_factor(a, x) / x;  // x^(a-1) e^-x / Gamma(a)
        double next;
        // A step of more than a factor 4 is not Newton's region: bisect instead.
        if (density > 0.0 && std::isfinite(density)) {
            const double delta = (lower ? f : -f) / density;  // Newton step for P
            const double curv = (a - 1.0) / x - 1.0;          // f'' / f' for P
            const double denom = 1.0 - 0.5 * delta * curv;
            next = (denom > 0.5 && denom < 2.0) ? x - delta / denom : x - delta;
        } else {
            next = kNaN;
        }
        if (!(next > lo && next < hi) || next > 4.0 * x + 1.0 || next < 0.25 * x) {
            // Out of the bracket, or too far: bisect (geometrically, without overflow).
            if (std::isinf(hi)) {
                next = 2.0 * x + 1.0;
            } else if (lo == 0.0) {
                next = 0.5 * hi;
            } else {
                next = std::exp(0.5 * (std::log(lo) + std::log(hi)));
            }
        }
        if (std::fabs(next - x) <= 4.0 * kEps * x) return next;
        if (!std::isinf(hi) && (hi - lo) <= 4.0 * kEps * hi) return 0.5 * (lo + hi);
        x = next;
    }
    return x;
}

}  // namespace

double stirling_error(double a) {
    if (!(a > 0.0)) return kNaN;
    if (a < 15.0) {
        return log_gamma(a + 1.0) - (a + 0.5) * std::log(a) + a -
               0.5 * std::log(2.0 * std::numbers::pi);
    }
    const double r = 1.0 / a;
    const double r2 = r * r;
    // 1/(12a) - 1/(360a^3) + 1/(1260a^5) - 1/(1680a^7) + 1/(1188a^9)
    return r * (1.0 / 12.0 -
                r2 * (1.0 / 360.0 - r2 * (1.0 / 1260.0 - r2 * (1.0 / 1680.0 - r2 / 1188.0))));
}

double gamma_p(double a, double x) {
    if (std::isnan(a) || std::isnan(x) || bad_args(a, x)) return kNaN;
    if (x == 0.0) return 0.0;
    if (std::isinf(x)) return 1.0;
    if (x < a + 1.0) return power_factor(a, x) * p_series(a, x);
    return 1.0 - a * power_factor(a, x) * q_fraction(a, x);
}

double gamma_q(double a, double x) {
    if (std::isnan(a) || std::isnan(x) || bad_args(a, x)) return kNaN;
    if (x == 0.0) return 1.0;
    if (std::isinf(x)) return 0.0;
    if (x < a + 1.0) return 1.0 - power_factor(a, x) * p_series(a, x);
    return a * power_factor(a, x) * q_fraction(a, x);
}

double gamma_p_inv(double a, double p) {
    if (std::isnan(a) || std::isnan(p) || !(a > 0.0) || std::isinf(a)) return kNaN;
    if (p <= 0.0) return 0.0;
    if (p >= 1.0) return kInf;
    if (p <= 0.5) return gamma_inv_tail(a, p, true);
    return gamma_inv_tail(a, 1.0 - p, false);  // 1 - p is exact for p >= 0.5
}

double gamma_q_inv(double a, double q) {
    if (std::isnan(a) || std::isnan(q) || !(a > 0.0) || std::isinf(a)) return kNaN;
    if (q >= 1.0) return 0.0;
    if (q <= 0.0) return kInf;
    if (q <= 0.5) return gamma_inv_tail(a, q, false);
    return gamma_inv_tail(a, 1.0 - q, true);
}

double normal_cdf(double z) {
    if (std::isnan(z)) return kNaN;
    return 0.5 * std::erfc(-z / std::numbers::sqrt2);
}

double normal_sf(double z) {
    if (std::isnan(z)) return kNaN;
    return 0.5 * std::erfc(z / std::numbers::sqrt2);
}

double normal_quantile(double p) {
    if (std::isnan(p) || p < 0.0 || p > 1.0) return kNaN;
    if (p == 0.0) return -kInf;
    if (p == 1.0) return kInf;
    if (p > 0.5) return -normal_quantile(1.0 - p);  // exact for p > 0.5; keeps the tail accurate
    // Acklam's rational approximation (relative error < 1.2e-9), then Halley steps on erfc.
    static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                   -2.759285104469687e+02, 1.383577518672690e+02,
                                   -3.066479806614716e+01, 2.506628277459239e+00};
    static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                   -1.556989798598866e+02, 6.680131188771972e+01,
                                   -1.328068155288572e+01};
    static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                   -2.400758277161838e+00, -2.549732539343734e+00,
                                   4.374664141464968e+00,  2.938163982698783e+00};
    static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                   2.445134137142996e+00, 3.754408661907416e+00};
    double x;
    if (p < 0.02425) {
        const double q = std::sqrt(-2.0 * std::log(p));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    } else {
        const double q = p - 0.5;
        const double r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
    }
    for (int i = 0; i < 2; ++i) {
        const double e = normal_cdf(x) - p;
        const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
        if (!std::isfinite(u)) break;
        x -= u / (1.0 + 0.5 * x * u);
    }
    return x;
}

}  // namespace imuwb::analysis
