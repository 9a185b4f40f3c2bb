// Bias against temperature from a warm-up record (temperature.hpp).
#include "imuwb/calib/temperature.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace imuwb::calib {
namespace {

constexpr std::size_t kTempMinBins = 4;  // order 1 with two degrees of freedom for its test
constexpr int kTempTestDof = 2;          // order k needs n_bins >= k + 1 + kTempTestDof
constexpr std::size_t kTempProgressStride = std::size_t{1} << 16;
constexpr double kTempSeFloor = 1e-3;       // a bin's SD floor, as a fraction of the pooled SD
constexpr double kTempScatterRatio = 4.0;   // a bin's SD above this times the median: a note
constexpr double kTempChi2Sigmas = 3.0;     // chi2/dof above 1 + this * sqrt(2/dof): a note
constexpr double kTempRoundingUlps = 64.0;  // chi2 changes below this many eps * |b|^2: none

std::string temp_num(double v, int digits = 4) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string temp_fixed(double v, int decimals = 2) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

TemperatureCalibration temp_fail(TemperatureCalibration c, std::string why) {
    c.status = Status::Error;
    c.message = std::move(why);
    c.channels.clear();
    return c;
}

TemperatureCalibration temp_cancelled(TemperatureCalibration c) {
    c.status = Status::Cancelled;
    c.message = "cancelled";
    c.channels.clear();
    c.notes.clear();
    return c;
}

// Continued fraction of the incomplete beta function (modified Lentz).
double temp_beta_cf(double a, double b, double x) {
    constexpr int kMaxIter = 500;
    constexpr double kEps = 1e-15, kTiny = 1e-300;
    const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
    double c = 1.0, d = 1.0 - qab * x / qap;
    if (std::abs(d) < kTiny) d = kTiny;
    d = 1.0 / d;
    double h = d;
    for (int m = 1; m <= kMaxIter; ++m) {
        const double m2 = 2.0 * m;
        double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if (std::abs(d) < kTiny) d = kTiny;
        c = 1.0 + aa / c;
        if (std::abs(c) < kTiny) c = kTiny;
        d = 1.0 / d;
        h *= d * c;
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if (std::abs(d) < kTiny) d = kTiny;
        c = 1.0 + aa / c;
        if (std::abs(c) < kTiny) c = kTiny;
        d = 1.0 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1.0) < kEps) break;
    }
    return h;
}

// Regularised incomplete beta I_x(a, b).
double temp_beta_inc(double a, double b, double x) {
    if (!(x > 0)) return 0.0;
    if (!(x < 1)) return 1.0;
    const double ln_bt =
        std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
    const double bt = std::exp(ln_bt);
    if (x < (a + 1.0) / (a + b + 2.0)) return bt * temp_beta_cf(a, b, x) / a;
    return 1.0 - bt * temp_beta_cf(b, a, 1.0 - x) / b;
}

struct TempBinSums {
    double sum = 0.0, sum2 = 0.0;  // of value - shift
};

struct TempBinTable {
    std::vector<std::size_t> n;
    std::vector<double> t_sum;
    std::vector<double> t_lo, t_hi;  // sample range of each bin
    std::vector<TempBinSums> acc;    // bin * channels + channel
};

// One weighted LS fit of order k on scaled x.
struct TempWlsFit {
    bool ok = false;
    Eigen::VectorXd a;    // coefficients on x = (T - T_ref) / h
    Eigen::MatrixXd cov;  // unscaled (R^T R)^-1
    double chi2 = 0.0;
    double rounding = 0.0;  // chi2 differences below this are rounding, not signal
};

TempWlsFit temp_wls(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<double>& se, int k) {
    const auto n = static_cast<Eigen::Index>(x.size());
    const Eigen::Index p = k + 1;
    TempWlsFit f;
    if (n < p) return f;
    // About the weighted mean (added back to a_0): accelerometer axes carry g, 1e3 times their
    // temperature effect, and a constant channel then gives chi2 = 0 exactly.
    double sw = 0.0, swy = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) {
        sw += 1.0 / (se[i] * se[i]);
        swy += y[i] / (se[i] * se[i]);
    }
    const double ybar = swy / sw;
    Eigen::MatrixXd A(n, p);
    Eigen::VectorXd b(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(i);
        const double w = 1.0 / se[u];
        double xp = 1.0;
        for (Eigen::Index j = 0; j < p; ++j) {
            A(i, j) = xp * w;
            xp *= x[u];
        }
        b(i) = (y[u] - ybar) * w;
    }
    f.rounding = kTempRoundingUlps * std::numeric_limits<double>::epsilon() * b.squaredNorm();
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
    const Eigen::MatrixXd R = qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
    for (Eigen::Index j = 0; j < p; ++j)
        if (!(std::abs(R(j, j)) > 0)) return f;
    f.a = qr.solve(b);
    const Eigen::MatrixXd Rinv =
        R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
    f.cov = Rinv * Rinv.transpose();
    f.chi2 = (A * f.a - b).squaredNorm();
    f.a(0) += ybar;
    f.ok = f.a.allFinite() && std::isfinite(f.chi2);
    return f;
}

// Condition number of the unweighted design [x^0 .. x^k].
double temp_design_condition(const std::vector<double>& x, int k) {
    const auto n = static_cast<Eigen::Index>(x.size());
    const Eigen::Index p = k + 1;
    Eigen::MatrixXd V(n, p);
    for (Eigen::Index i = 0; i < n; ++i) {
        double xp = 1.0;
        for (Eigen::Index j = 0; j < p; ++j) {
            V(i, j) = xp;
            xp *= x[static_cast<std::size_t>(i)];
        }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(V.transpose() * V));
    if (es.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
    const Eigen::VectorXd ev = es.eigenvalues();  // ascending
    // Through data(): GCC 12's -Wnull-dereference sees a possibly empty vector in ev(0).
    if (ev.size() != p || ev.data() == nullptr) return std::numeric_limits<double>::infinity();
    const double lo = ev.data()[0], hi = ev.data()[p - 1];
    if (!(lo > 0) || !(hi > 0)) return std::numeric_limits<double>::infinity();
    return std::sqrt(hi / lo);
}

const char* temp_binning_name(TempBinning b) {
    return b == TempBinning::Temperature ? "temperature" : "time";
}

std::string check_temp_options(const TempFitOptions& o) {
    if (o.binning == TempBinning::Temperature &&
        !(o.bin_width_degc > 0 && std::isfinite(o.bin_width_degc)))
        return "bin_width_degc must be a positive number of degC (got " +
               temp_num(o.bin_width_degc) + ")";
    if (o.binning == TempBinning::Time && !(o.window_s > 0 && std::isfinite(o.window_s)))
        return "window_s must be a positive number of seconds (got " + temp_num(o.window_s) + ")";
    if (o.max_order < 0 || o.max_order > kTempMaxOrder)
        return "max_order must be 0.." + std::to_string(kTempMaxOrder) + " (got " +
               std::to_string(o.max_order) + ")";
    if (!(o.alpha > 0 && o.alpha < 0.5))
        return "alpha (the F-test level) must be in (0, 0.5) (got " + temp_num(o.alpha) + ")";
    if (o.min_samples_per_bin < 2)
        return "min_samples_per_bin must be at least 2 (a standard error needs two samples)";
    if (!(o.min_swing_degc >= 0 && std::isfinite(o.min_swing_degc)))
        return "min_swing_degc must be a non-negative number of degC (got " +
               temp_num(o.min_swing_degc) + ")";
    if (!(o.max_condition > 1)) return "max_condition must be above 1";
    if (std::isinf(o.t_ref_degc)) return "t_ref_degc must be finite (or NaN: mid of the range)";
    return {};
}

// The first non-finite entry, or npos.
std::size_t temp_first_non_finite(std::span<const double> v) {
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i])) return i;
    return std::string::npos;
}

TempChannelFit fit_temp_channel(const TempChannelInput& in, const TemperatureCalibration& r,
                                const std::vector<double>& bin_t, const std::vector<double>& bin_y,
                                const std::vector<double>& bin_sd,
                                const std::vector<std::size_t>& bin_n, const TempFitOptions& o) {
    TempChannelFit f;
    f.name = in.name;
    f.unit = in.unit;
    f.t_ref = r.t_ref;
    f.t_min = r.t_min;
    f.t_max = r.t_max;
    const std::size_t nb = bin_t.size();
    const std::string u = in.unit.empty() ? "" : " " + in.unit;

    // Standard errors, with a floor (a bin whose samples are all equal would weigh infinitely).
    double pooled_ss = 0.0, pooled_dof = 0.0;
    for (std::size_t i = 0; i < nb; ++i) {
        pooled_ss += bin_sd[i] * bin_sd[i] * static_cast<double>(bin_n[i] - 1);
        pooled_dof += static_cast<double>(bin_n[i] - 1);
    }
    f.sample_std = std::sqrt(pooled_ss / pooled_dof);
    std::vector<double> se(nb);
    for (std::size_t i = 0; i < nb; ++i) {
        const double rn = std::sqrt(static_cast<double>(bin_n[i]));
        se[i] = f.sample_std > 0 ? std::max(bin_sd[i], kTempSeFloor * f.sample_std) / rn : 1.0 / rn;
    }
    if (!(f.sample_std > 0))
        f.notes.push_back(
            "no scatter within any bin (a constant channel?): bins weighted by "
            "their sample counts");

    // Motion or disturbances: bins whose scatter is far above the typical one.
    {
        std::vector<double> sds = bin_sd;
        std::nth_element(sds.begin(), sds.begin() + static_cast<std::ptrdiff_t>(nb / 2), sds.end());
        const double median = sds[nb / 2];
        std::size_t loud = 0;
        for (double s : bin_sd)
            loud += median > 0 && s > kTempScatterRatio * median;
        if (loud > 0)
            f.notes.push_back(std::to_string(loud) + " of " + std::to_string(nb) +
                              " bins scatter more than " + temp_num(kTempScatterRatio, 2) +
                              "x the median bin: motion or a disturbance? (the record should "
                              "be static)");
    }

    for (std::size_t i = 0; i < nb; ++i)
        f.bins.push_back({bin_t[i], bin_y[i], se[i], bin_n[i]});

    const double h = std::max(r.t_max - r.t_ref, r.t_ref - r.t_min);
    std::vector<double> x(nb);
    for (std::size_t i = 0; i < nb; ++i)
        x[i] = (bin_t[i] - r.t_ref) / h;

    // The highest order the bins and the conditioning support.
    int kmax = std::min<int>(o.max_order, static_cast<int>(nb) - 1 - kTempTestDof);
    if (kmax < o.max_order)
        f.notes.push_back(std::to_string(nb) + " bins support order " + std::to_string(kmax) +
                          " at most (order k needs k + 3 bins): orders above were not tried; "
                          "a wider swing or narrower bins would allow more");
    while (kmax > 0 && temp_design_condition(x, kmax) > o.max_condition) {
        f.notes.push_back("order " + std::to_string(kmax) +
                          " is ill-conditioned on these bin temperatures (condition number above " +
                          temp_num(o.max_condition, 3) + "): not tried");
        --kmax;
    }

    std::vector<TempWlsFit> fits;
    for (int k = 0; k <= kmax; ++k) {
        TempWlsFit fit = temp_wls(x, bin_y, se, k);
        if (!fit.ok) {
            f.notes.push_back("order " + std::to_string(k) +
                              " could not be solved on these bins: not tried");
            break;
        }
        fits.push_back(std::move(fit));
    }
    if (fits.empty()) {  // not for finite bins (order 0 is a weighted mean); never indexed
        f.notes.push_back("the weighted least-squares fit could not be solved on these bins");
        return f;
    }
    kmax = static_cast<int>(fits.size()) - 1;
    f.max_supported_order = kmax;

    // Nested F-tests, k against k - 1; the order is the highest significant k.
    int chosen = 0;
    for (int k = 1; k <= kmax; ++k) {
        TempOrderTest t;
        t.order = k;
        t.chi2 = fits[static_cast<std::size_t>(k)].chi2;
        t.dof = static_cast<int>(nb) - k - 1;
        const double diff = fits[static_cast<std::size_t>(k - 1)].chi2 - t.chi2;
        const double noise_floor = fits[0].rounding;
        if (!(diff > noise_floor))
            t.f = 0.0;
        else if (!(t.chi2 > noise_floor))
            t.f = std::numeric_limits<double>::infinity();
        else
            t.f = diff / (t.chi2 / t.dof);
        t.p_value = f_distribution_sf(t.f, 1.0, t.dof);
        t.significant = t.p_value < o.alpha;
        if (t.significant) chosen = k;
        f.tests.push_back(t);
    }
    f.order = chosen;

    const TempWlsFit& best = fits[static_cast<std::size_t>(chosen)];
    f.chi2 = best.chi2;
    f.dof = static_cast<int>(nb) - chosen - 1;
    f.chi2_reduced = f.chi2 / f.dof;
    const double scale = std::max(1.0, f.chi2_reduced);
    const int p = chosen + 1;
    f.covariance.resize(p, p);
    f.coeffs.resize(static_cast<std::size_t>(p));
    f.sigmas.resize(static_cast<std::size_t>(p));
    for (int i = 0; i < p; ++i) {
        const double hi = std::pow(h, i);
        f.coeffs[static_cast<std::size_t>(i)] = best.a(i) / hi;
        for (int j = 0; j < p; ++j)
            f.covariance(i, j) = scale * best.cov(i, j) / (hi * std::pow(h, j));
    }
    for (int i = 0; i < p; ++i)
        f.sigmas[static_cast<std::size_t>(i)] = std::sqrt(f.covariance(i, i));
    if (f.chi2_reduced > 1.0 + kTempChi2Sigmas * std::sqrt(2.0 / f.dof))
        f.notes.push_back("chi2/dof = " + temp_num(f.chi2_reduced, 3) +
                          ": the bin means scatter more than their standard errors (noise "
                          "beyond white: bias instability, drift, motion); uncertainties scaled "
                          "by sqrt(chi2/dof), and the order tests, which assume independent "
                          "bins, may then favour a higher order");

    double wsum = 0.0;
    for (double s : se)
        wsum += 1.0 / (s * s);
    f.rms_before = std::sqrt(fits[0].chi2 / wsum);
    f.rms_after = std::sqrt(best.chi2 / wsum);

    if (chosen >= 1) {
        f.slope = f.coeffs[1];
        f.slope_sigma = f.sigmas[1];
    } else if (kmax >= 1) {
        const TempWlsFit& one = fits[1];
        const double s1 = std::max(1.0, one.chi2 / (static_cast<double>(nb) - 2.0));
        f.slope = 0.0;
        f.slope_sigma = std::sqrt(s1 * one.cov(1, 1)) / h;
        f.notes.push_back(
            "no significant temperature dependence: an order-1 fit gives a slope of " +
            temp_num(one.a(1) / h, 3) + " +- " + temp_num(f.slope_sigma, 3) + u +
            "/degC (p = " + temp_num(f.tests.front().p_value, 3) + ")");
    } else {
        f.slope = 0.0;
        f.slope_sigma = std::numeric_limits<double>::quiet_NaN();
    }
    if (chosen == kmax && kmax > 0 && kmax < o.max_order)
        f.notes.push_back("the order is the highest the bins allowed: a wider swing may show more");
    return f;
}

std::string temp_binning_text(const TemperatureCalibration& c) {
    return c.binning == TempBinning::Temperature
               ? temp_num(c.bin_width, 3) + " degC temperature bins"
               : temp_num(c.bin_width, 4) + " s time windows";
}

}  // namespace

double f_distribution_sf(double f, double d1, double d2) {
    if (std::isnan(f) || !(d1 > 0) || !(d2 > 0)) return std::numeric_limits<double>::quiet_NaN();
    if (!(f > 0)) return 1.0;
    if (std::isinf(f)) return 0.0;
    // P(F > f) = I_{d2 / (d2 + d1 f)}(d2 / 2, d1 / 2).
    return temp_beta_inc(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f));
}

const TempChannelFit* TemperatureCalibration::find(std::string_view name) const {
    for (const auto& ch : channels)
        if (ch.name == name) return &ch;
    return nullptr;
}

TemperatureCalibration fit_temperature(std::span<const double> time_s,
                                       std::span<const double> temperature_degc,
                                       std::span<const TempChannelInput> channels,
                                       const TempFitOptions& o, const ProgressFn& progress) {
    TemperatureCalibration r;
    r.method = "binned-wls-ftest";
    r.binning = o.binning;
    r.bin_width = o.binning == TempBinning::Temperature ? o.bin_width_degc : o.window_s;
    r.alpha = o.alpha;
    r.max_order = o.max_order;
    if (const std::string why = check_temp_options(o); !why.empty()) return temp_fail(r, why);
    if (!report_progress(progress, 0.0)) return temp_cancelled(r);

    const std::size_t n = temperature_degc.size();
    r.samples = n;
    if (time_s.size() != n)
        return temp_fail(r, "time has " + std::to_string(time_s.size()) +
                                " samples and temperature " + std::to_string(n) +
                                ": expected one temperature per time");
    if (channels.empty())
        return temp_fail(r, "no channels: expected at least one channel of values (e.g. gyro x)");
    for (std::size_t c = 0; c < channels.size(); ++c)
        if (channels[c].values.size() != n)
            return temp_fail(r, "channel '" + channels[c].name + "' has " +
                                    std::to_string(channels[c].values.size()) + " values for " +
                                    std::to_string(n) +
                                    " temperatures: expected one value per sample");
    const std::size_t need = kTempMinBins * o.min_samples_per_bin;
    if (n < need)
        return temp_fail(r, std::to_string(n) + " samples: expected at least " +
                                std::to_string(need) + " (" + std::to_string(kTempMinBins) +
                                " bins of min_samples_per_bin " +
                                std::to_string(o.min_samples_per_bin) + ")");
    if (const auto i = temp_first_non_finite(time_s); i != std::string::npos)
        return temp_fail(
            r, "time[" + std::to_string(i) + "] is " + temp_num(time_s[i]) +
                   ": expected finite seconds in every sample (drop invalid samples first)");
    if (const auto i = temp_first_non_finite(temperature_degc); i != std::string::npos)
        return temp_fail(
            r, "temperature[" + std::to_string(i) + "] is " + temp_num(temperature_degc[i]) +
                   ": expected finite degC in every sample (drop invalid samples first)");
    for (const auto& ch : channels)
        if (const auto i = temp_first_non_finite(ch.values); i != std::string::npos)
            return temp_fail(r,
                             "channel '" + ch.name + "' value[" + std::to_string(i) + "] is " +
                                 temp_num(ch.values[i]) +
                                 ": expected finite values in every sample (drop invalid samples "
                                 "first)");
    for (std::size_t i = 1; i < n; ++i)
        if (time_s[i] < time_s[i - 1])
            return temp_fail(r, "time goes back at sample " + std::to_string(i) + " (" +
                                    temp_num(time_s[i - 1], 10) + " -> " + temp_num(time_s[i], 10) +
                                    " s): expected the non-decreasing times of one record");
    r.duration_s = time_s[n - 1] - time_s[0];
    const auto [lo_it, hi_it] =
        std::minmax_element(temperature_degc.begin(), temperature_degc.end());
    const double t_lo = *lo_it, t_hi = *hi_it, swing = t_hi - t_lo;
    if (!(swing > 0))
        return temp_fail(r, "every sample has the same temperature (" + temp_fixed(t_lo) +
                                " degC): expected a warm-up record whose temperature changes by at "
                                "least " +
                                temp_num(o.min_swing_degc, 3) + " degC");
    if (swing < o.min_swing_degc)
        return temp_fail(
            r, "the temperature swing " + temp_fixed(swing, 3) + " degC (" + temp_fixed(t_lo) +
                   " to " + temp_fixed(t_hi) + ") is below " + temp_num(o.min_swing_degc, 3) +
                   " degC: no temperature dependence can be resolved; record a warm-up "
                   "from a cold start (or heat the unit) over a wider range");
    if (!report_progress(progress, 0.05)) return temp_cancelled(r);

    // Bins.
    const std::size_t nc = channels.size();
    const double nbins_d = o.binning == TempBinning::Temperature
                               ? std::ceil(swing / o.bin_width_degc)
                               : std::floor(r.duration_s / o.window_s) + 1.0;
    if (!(nbins_d <= static_cast<double>(n)))  // checked before the cast (and the allocation)
        return temp_fail(
            r, "the " + temp_binning_text(r) + " make " + temp_num(nbins_d, 6) + " bins for " +
                   std::to_string(n) +
                   " samples: expected wider bins (at least min_samples_per_bin each)");
    const std::size_t nbins = std::max<std::size_t>(static_cast<std::size_t>(nbins_d), 1);
    TempBinTable b;
    b.n.assign(nbins, 0);
    b.t_sum.assign(nbins, 0.0);
    b.t_lo.assign(nbins, std::numeric_limits<double>::infinity());
    b.t_hi.assign(nbins, -std::numeric_limits<double>::infinity());
    b.acc.assign(nbins * nc, {});
    std::vector<double> shift(nc);
    for (std::size_t c = 0; c < nc; ++c)
        shift[c] = channels[c].values[0];  // sums of squares about a nearby value: no cancellation
    const double last_bin = static_cast<double>(nbins - 1);
    for (std::size_t i = 0; i < n; ++i) {
        if (i % kTempProgressStride == 0 && i > 0 &&
            !report_progress(progress,
                             0.05 + 0.65 * static_cast<double>(i) / static_cast<double>(n)))
            return temp_cancelled(r);
        const double t = temperature_degc[i];
        const double pos = o.binning == TempBinning::Temperature
                               ? (t - t_lo) / o.bin_width_degc
                               : (time_s[i] - time_s[0]) / o.window_s;
        const auto k = static_cast<std::size_t>(std::clamp(std::floor(pos), 0.0, last_bin));
        b.n[k]++;
        b.t_sum[k] += t;
        b.t_lo[k] = std::min(b.t_lo[k], t);
        b.t_hi[k] = std::max(b.t_hi[k], t);
        for (std::size_t c = 0; c < nc; ++c) {
            const double v = channels[c].values[i] - shift[c];
            TempBinSums& a = b.acc[k * nc + c];
            a.sum += v;
            a.sum2 += v * v;
        }
    }
    std::vector<std::size_t> used;
    for (std::size_t k = 0; k < nbins; ++k) {
        if (b.n[k] >= o.min_samples_per_bin)
            used.push_back(k);
        else if (b.n[k] > 0)
            r.bins_dropped++;
    }
    r.bins_used = used.size();
    if (used.size() < kTempMinBins)
        return temp_fail(r, "only " + std::to_string(used.size()) + " bins (" +
                                temp_binning_text(r) + ") hold at least " +
                                std::to_string(o.min_samples_per_bin) +
                                " samples: expected at least " + std::to_string(kTempMinBins) +
                                " to test a slope (narrower bins or a longer record)");
    r.t_min = std::numeric_limits<double>::infinity();
    r.t_max = -std::numeric_limits<double>::infinity();
    for (std::size_t k : used) {
        r.t_min = std::min(r.t_min, b.t_lo[k]);
        r.t_max = std::max(r.t_max, b.t_hi[k]);
    }
    if (!(r.t_max - r.t_min >= o.min_swing_degc) || !(r.t_max > r.t_min))
        return temp_fail(r, "the bins that hold enough samples span " +
                                temp_fixed(r.t_max - r.t_min, 3) + " degC, below " +
                                temp_num(o.min_swing_degc, 3) +
                                " degC: no temperature dependence can be resolved (a longer record "
                                "or smaller min_samples_per_bin)");
    r.t_ref = std::isnan(o.t_ref_degc) ? 0.5 * (r.t_min + r.t_max) : o.t_ref_degc;
    if (r.bins_dropped > 0)
        r.notes.push_back(std::to_string(r.bins_dropped) + " bins with fewer than " +
                          std::to_string(o.min_samples_per_bin) + " samples were dropped");
    if (!std::isnan(o.t_ref_degc) && (r.t_ref < r.t_min || r.t_ref > r.t_max))
        r.notes.push_back("T_ref " + temp_fixed(r.t_ref) +
                          " degC lies outside the calibrated range " + temp_fixed(r.t_min) +
                          " to " + temp_fixed(r.t_max) +
                          " degC: the coefficients describe an extrapolation there (compensation "
                          "clamps to the range)");

    std::vector<double> bin_t(used.size()), bin_y(used.size()), bin_sd(used.size());
    std::vector<std::size_t> bin_n(used.size());
    for (std::size_t j = 0; j < used.size(); ++j) {
        bin_n[j] = b.n[used[j]];
        bin_t[j] = b.t_sum[used[j]] / static_cast<double>(bin_n[j]);
    }
    for (std::size_t c = 0; c < nc; ++c) {
        if (!report_progress(progress,
                             0.7 + 0.3 * static_cast<double>(c) / static_cast<double>(nc)))
            return temp_cancelled(r);
        for (std::size_t j = 0; j < used.size(); ++j) {
            const TempBinSums& a = b.acc[used[j] * nc + c];
            const double m = static_cast<double>(bin_n[j]);
            const double mean = a.sum / m;
            bin_y[j] = shift[c] + mean;
            bin_sd[j] = std::sqrt(std::max(0.0, (a.sum2 - m * mean * mean) / (m - 1.0)));
            if (!std::isfinite(a.sum) || !std::isfinite(a.sum2) || !std::isfinite(bin_y[j]) ||
                !std::isfinite(bin_sd[j]))
                return temp_fail(r,
                                 "channel '" + channels[c].name +
                                     "': its values overflow when summed (a bin's mean or SD is "
                                     "not finite): expected a sensor's values, not near the limits "
                                     "of double");
        }
        TempChannelFit f = fit_temp_channel(channels[c], r, bin_t, bin_y, bin_sd, bin_n, o);
        if (f.coeffs.empty())
            return temp_fail(
                r, "channel '" + channels[c].name +
                       "': the weighted least-squares fit could not be solved on its " +
                       std::to_string(bin_n.size()) + " bins: expected finite values of a sensor");
        if (f.name.empty()) f.name = "channel " + std::to_string(c);
        r.channels.push_back(std::move(f));
    }
    if (!report_progress(progress, 1.0)) return temp_cancelled(r);
    return r;
}

double evaluate(const TempChannelFit& fit, double t_degc) {
    if (fit.coeffs.empty()) return 0.0;
    if (std::isnan(t_degc)) return std::numeric_limits<double>::quiet_NaN();
    const double d = std::clamp(t_degc, fit.t_min, fit.t_max) - fit.t_ref;
    double v = 0.0;  // Horner
    for (auto it = fit.coeffs.rbegin(); it != fit.coeffs.rend(); ++it)
        v = v * d + *it;
    return v;
}

double compensate(const TempChannelFit& fit, double value, double t_degc) {
    return value - evaluate(fit, t_degc);
}

std::string temperature_table(const TemperatureCalibration& c) {
    const int n = c.max_order;
    std::string s = "channel,unit,order,t_ref_degc,t_min_degc,t_max_degc";
    for (int k = 0; k <= n; ++k)
        s += ",c" + std::to_string(k);
    for (int k = 0; k <= n; ++k)
        s += ",sigma_c" + std::to_string(k);
    s += "\n";
    if (c.status != Status::Ok) return s;
    char buf[64];
    auto num = [&](double v) {
        std::snprintf(buf, sizeof buf, ",%.10g", v);
        s += buf;
    };
    for (const auto& ch : c.channels) {
        s += ch.name + "," + ch.unit + "," + std::to_string(ch.order);
        num(ch.t_ref);
        num(ch.t_min);
        num(ch.t_max);
        for (int k = 0; k <= n; ++k)
            num(k < static_cast<int>(ch.coeffs.size()) ? ch.coeffs[static_cast<std::size_t>(k)]
                                                       : 0.0);
        for (int k = 0; k <= n; ++k)
            num(k < static_cast<int>(ch.sigmas.size()) ? ch.sigmas[static_cast<std::size_t>(k)]
                                                       : 0.0);
        s += "\n";
    }
    return s;
}

nlohmann::json to_json(const TemperatureCalibration& c) {
    nlohmann::json j;
    j["status"] = to_string(c.status);
    if (c.status != Status::Ok) {
        j["message"] = c.message;
        return j;
    }
    j["method"] = c.method;
    j["model"] =
        "bias(T) = sum_k c_k (T - t_ref)^k, T clamped to [t_min, t_max]; "
        "compensated = value - bias(T)";
    j["binning"] = temp_binning_name(c.binning);
    j[c.binning == TempBinning::Temperature ? "bin_width_degc" : "window_s"] = c.bin_width;
    j["order_criterion"] = "nested F-test, highest significant order";
    j["alpha"] = c.alpha;
    j["max_order"] = c.max_order;
    j["samples"] = c.samples;
    j["bins_used"] = c.bins_used;
    j["bins_dropped"] = c.bins_dropped;
    j["duration_s"] = c.duration_s;
    j["t_min_degc"] = c.t_min;
    j["t_max_degc"] = c.t_max;
    j["t_ref_degc"] = c.t_ref;
    nlohmann::json chans = nlohmann::json::array();
    for (const auto& ch : c.channels) {
        nlohmann::json o;
        o["name"] = ch.name;
        o["unit"] = ch.unit;
        o["order"] = ch.order;
        o["max_supported_order"] = ch.max_supported_order;
        o["coefficients"] = ch.coeffs;
        o["sigmas"] = ch.sigmas;
        nlohmann::json cov = nlohmann::json::array();
        for (Eigen::Index i = 0; i < ch.covariance.rows(); ++i) {
            nlohmann::json row = nlohmann::json::array();
            for (Eigen::Index k = 0; k < ch.covariance.cols(); ++k)
                row.push_back(ch.covariance(i, k));
            cov.push_back(row);
        }
        o["covariance"] = cov;
        o["t_ref_degc"] = ch.t_ref;
        o["t_min_degc"] = ch.t_min;
        o["t_max_degc"] = ch.t_max;
        o["slope_per_degc"] = ch.slope;
        o["slope_sigma_per_degc"] = ch.slope_sigma;
        o["rms_before"] = ch.rms_before;
        o["rms_after"] = ch.rms_after;
        o["sample_std"] = ch.sample_std;
        o["chi2"] = ch.chi2;
        o["dof"] = ch.dof;
        o["chi2_reduced"] = ch.chi2_reduced;
        nlohmann::json tests = nlohmann::json::array();
        for (const auto& t : ch.tests)
            tests.push_back({{"order", t.order},
                             {"chi2", t.chi2},
                             {"dof", t.dof},
                             {"f", std::isinf(t.f) ? nlohmann::json(nullptr) : nlohmann::json(t.f)},
                             {"p_value", t.p_value},
                             {"significant", t.significant}});
        o["order_tests"] = tests;
        std::vector<double> bt, bm, be;
        std::vector<std::size_t> bn;
        for (const auto& b : ch.bins) {
            bt.push_back(b.t_degc);
            bm.push_back(b.mean);
            be.push_back(b.std_error);
            bn.push_back(b.samples);
        }
        o["bins"] = {{"t_degc", bt}, {"mean", bm}, {"std_error", be}, {"samples", bn}};
        o["notes"] = ch.notes;
        chans.push_back(std::move(o));
    }
    j["channels"] = chans;
    j["notes"] = c.notes;
    j["table"] = temperature_table(c);
    return j;
}

std::string describe(const TemperatureCalibration& c) {
    if (c.status != Status::Ok) return std::string("no temperature calibration: ") + c.message;
    std::string s = "bias against temperature: " + std::to_string(c.channels.size()) +
                    " channel(s), " + std::to_string(c.samples) + " samples over " +
                    temp_num(c.duration_s, 4) + " s, " + temp_fixed(c.t_min) + " to " +
                    temp_fixed(c.t_max) + " degC\n";
    s += "  " + std::to_string(c.bins_used) + " bins (" + temp_binning_text(c) + "), order 0.." +
         std::to_string(c.max_order) + " by nested F-tests at " + temp_num(100 * c.alpha, 3) +
         " %, T_ref " + temp_fixed(c.t_ref) + " degC\n";
    s += "  bias(T) = sum c_k (T - T_ref)^k, T clamped to [T_min, T_max]; compensated = value - "
         "bias(T)\n";
    for (const auto& ch : c.channels) {
        const std::string u = ch.unit.empty() ? "" : " " + ch.unit;
        s += "  " + ch.name + (ch.unit.empty() ? "" : " [" + ch.unit + "]") + ": order " +
             std::to_string(ch.order) + " (of " + std::to_string(ch.max_supported_order) +
             " supported)";
        if (ch.order >= 1)
            s += ", slope at T_ref " + temp_num(ch.slope, 4) + " +- " +
                 temp_num(ch.slope_sigma, 2) + u + "/degC";
        s += "\n    ";
        for (std::size_t k = 0; k < ch.coeffs.size(); ++k)
            s += (k ? ", c" : "c") + std::to_string(k) + " = " + temp_num(ch.coeffs[k], 6) +
                 " +- " + temp_num(ch.sigmas[k], 2);
        s += "\n    bias spread " + temp_num(ch.rms_before, 3) + " -> " +
             temp_num(ch.rms_after, 3) + u + " RMS after the fit; one sample's noise " +
             temp_num(ch.sample_std, 3) + u + "; chi2/dof " + temp_num(ch.chi2_reduced, 3) + "\n";
        for (const auto& n : ch.notes)
            s += "    note: " + n + "\n";
    }
    for (const auto& n : c.notes)
        s += "  note: " + n + "\n";
    return s;
}

}  // namespace imuwb::calib
